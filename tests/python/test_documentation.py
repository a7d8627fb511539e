"""documentation/ inside every packaged FMU (written at packaging by xtask/src/documentation), read
from the zip as a tool or a user opens it: every variable of the package's own modelDescription.xml
(FMI 2.0's ScalarVariables, FMI 3.0's variables with an array's dimensions) is in the page's
variables table with its value reference, causality, unit and display unit (FMI 3.0's through its
declaredType where the variable writes none); every attribute of <CoSimulation> and
<ModelExchange> with its value; every link resolves to a file of the FMU (an anchor to an id of the
page) and every file of documentation/ is linked; the licence files are the repository's; and every
table the page took from a Markdown file is that file's table today (the vehicle's validation table
is the README's). The vehicle's FMI 3.0 package has a page of its own, FMI 3.0's: its
instantiationToken, its terminals with their members, its icon."""

import os
import posixpath
import re
import xml.etree.ElementTree as ET
import zipfile
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

from conftest import ALL_ENV_VAR, ALL_FMUS, FMI3_ENV_VAR, packaged

ROOT = Path(__file__).resolve().parents[2]
LICENCES = {"LICENSE-MIT.txt": "LICENSE-MIT", "LICENSE-APACHE.txt": "LICENSE-APACHE"}
FMI2_TYPES = ("Real", "Integer", "Boolean", "String", "Enumeration")
TERMINALS = "terminalsAndIcons/terminalsAndIcons.xml"


@pytest.fixture(scope="session", params=(ALL_FMUS or [ALL_ENV_VAR]) + [FMI3_ENV_VAR],
                ids=[os.path.splitext(os.path.basename(p))[0] for p in ALL_FMUS] + ["HalfVehicleRoll-fmi3"])
def each_package_path(request):
    """Each FMU of the project (conftest's each_fmu_path, the FMI 2.0 packages), then the vehicle's
    FMI 3.0 package, whose page is generated from its own files."""
    if request.param in (ALL_ENV_VAR, FMI3_ENV_VAR):
        return packaged(request.param)  # the FMI 3.0 package's path, or fails with what to do
    if not os.path.isfile(request.param):
        pytest.fail(f"{request.param} (in {ALL_ENV_VAR}) does not exist. Run `cargo xtask test`.", pytrace=False)
    return request.param


class Page(HTMLParser):
    """The ids, the links (tag, attribute, value) and the tables (attributes, rows of cell texts)."""

    def __init__(self, text):
        super().__init__()
        self.ids, self.links, self.tables, self._cell = [], [], [], None
        self.feed(text)
        self.close()

    def handle_starttag(self, tag, attrs):
        attributes = dict(attrs)
        if "id" in attributes:
            self.ids.append(attributes["id"])
        self.links += [(tag, key, value) for key, value in attrs if key in ("href", "src")]
        if tag == "table":
            self.tables.append({"attributes": attributes, "rows": []})
        elif tag == "tr":
            self.tables[-1]["rows"].append([])
        elif tag in ("td", "th"):
            self._cell = []

    def handle_endtag(self, tag):
        if tag in ("td", "th"):
            self.tables[-1]["rows"][-1].append(" ".join("".join(self._cell).split()))
            self._cell = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)

    def table(self, table_id):
        found = [t for t in self.tables if t["attributes"].get("id") == table_id]
        assert len(found) == 1, f"one table {table_id!r}, found {len(found)}"
        return found[0]["rows"]


def read(fmu_path):
    with zipfile.ZipFile(fmu_path) as fmu:
        files = {name: fmu.read(name) for name in fmu.namelist()}
    return files, Page(files["documentation/index.html"].decode("utf-8")), ET.fromstring(files["modelDescription.xml"])


def variables(root):
    """name → (value reference, causality, unit, display unit, dimensions) as the XML gives them:
    FMI 2.0's ScalarVariable with its type element, or FMI 3.0's variable element; a unit or display
    unit the variable leaves out from its declaredType (FMI 2.0's SimpleType, FMI 3.0's Float64Type,
    …); an FMI 3.0 array's dimensions (a Dimension's start, or the name of the structural parameter
    its valueReference names) joined by " × ", as the page shows them."""
    if root.get("fmiVersion") == "3.0":
        declared = {t.get("name"): t for t in root.iterfind("TypeDefinitions/*")}
        elements = [(v, v) for v in root.find("ModelVariables")]
    else:
        declared = {t.get("name"): t[0] for t in root.iterfind("TypeDefinitions/SimpleType")}
        elements = [(v, next(c for c in v if c.tag in FMI2_TYPES))
                    for v in root.iterfind("ModelVariables/ScalarVariable")]
    names = {variable.get("valueReference"): variable.get("name") for variable, _ in elements}
    result = {}
    for variable, kind in elements:
        base = declared.get(kind.get("declaredType"))
        get = lambda key: kind.get(key) or (base.get(key) if base is not None else None) or ""
        sizes = (d.get("start") or names[d.get("valueReference")] for d in variable.iterfind("Dimension"))
        dimensions = " × ".join(sizes)
        result[variable.get("name")] = (variable.get("valueReference"), variable.get("causality", "local"),
                                        get("unit"), get("displayUnit"), dimensions)
    return result


def test_every_variable_is_in_the_table_with_its_unit(each_package_path):
    _, page, root = read(each_package_path)
    header, *rows = page.table("variables-table")
    expected = variables(root)
    arrays = any(dimensions for *_, dimensions in expected.values())
    assert ("dimensions" in header) == arrays, "a dimensions column when there is an array"
    columns = ["name", "value reference", "causality", "unit", "display unit"] + (["dimensions"] if arrays else [])
    column = {name: header.index(name) for name in columns}
    shown = {row[column["name"]]: tuple(row[column[c]] for c in columns[1:]) for row in rows}
    assert len(rows) == len(expected) and shown == {name: v[:len(columns) - 1] for name, v in expected.items()}
    assert any(unit for _, _, unit, *_ in expected.values()), "the FMU has units, and the page shows them"


def test_every_capability_flag_is_there_with_its_value(each_package_path):
    _, page, root = read(each_package_path)
    for element, table in (("CoSimulation", "capabilities-table"), ("ModelExchange", "model-exchange-table")):
        interface = root.find(element)
        if interface is None:
            assert table not in page.ids, f"a {table} for an FMU without <{element}>"
            continue
        header, *rows = page.table(table)
        assert header[2] == f"what it means (FMI {root.get('fmiVersion')})"
        flags = {row[0]: row[1] for row in rows}
        written = interface.attrib
        assert written and all(flags[key] == value for key, value in written.items()), (element, written, flags)


def test_every_link_resolves_to_a_file_of_the_fmu(each_package_path):
    files, page, _ = read(each_package_path)
    linked = set()
    assert page.links, "the page links at least the licences"
    for tag, attribute, value in page.links:
        parts = urlsplit(value)
        assert not parts.scheme and not parts.netloc, f"<{tag} {attribute}={value!r}> leaves the FMU"
        if not parts.path:
            assert parts.fragment in page.ids, f"<{tag} {attribute}={value!r}>: no such id in the page"
            continue
        target = posixpath.normpath(posixpath.join("documentation", unquote(parts.path)))
        assert target in files, f"<{tag} {attribute}={value!r}>: {target} is not in the FMU"
        linked.add(target)
    documentation = {name for name in files if name.startswith("documentation/")}
    assert documentation - linked == {"documentation/index.html"}, "every other file of documentation/ is linked"


def test_the_licence_files_are_the_repositorys_and_linked(each_package_path):
    files, page, _ = read(each_package_path)
    for name, source in LICENCES.items():
        assert files[f"documentation/{name}"] == (ROOT / source).read_bytes(), name
        assert ("a", "href", name) in page.links, name


def markdown_table(path, section, index):
    """The index-th table (from 1) of the Markdown section, its cells as plain text, written here
    apart from the generator: the section runs to the next heading of its level or above."""
    level, fence, tables, current = None, False, [], []
    for line in (ROOT / path).read_text(encoding="utf-8").splitlines():
        if line.lstrip().startswith(("```", "~~~")):
            fence = not fence
        heading = None if fence else re.match(r"(#{1,6}) (.*)", line)
        if heading and level is not None and len(heading[1]) <= level:
            break
        if heading and level is None and heading[2].strip() == section:
            level = len(heading[1])
        if level is not None and not fence and line.lstrip().startswith("|"):
            current.append(line.strip())
        elif current:
            tables.append(current)
            current = []
    tables.append(current)
    assert level is not None, f"{path} has no section {section!r}"
    rows = [[cell.strip() for cell in re.split(r"(?<!\\)\|", line.strip("|"))] for line in tables[index - 1]]
    plain = lambda cell: re.sub(r"\\(.)", r"\1", cell.replace("`", "").replace("**", ""))
    return [[" ".join(plain(cell).split()) for cell in row] for row in rows[:1] + rows[2:]]


def test_tables_from_markdown_are_the_files_tables(each_package_path):
    _, page, _ = read(each_package_path)
    for table in page.tables:
        attributes = table["attributes"]
        if "data-source" in attributes:
            expected = markdown_table(attributes["data-source"], attributes["data-section"], int(attributes["data-index"]))
            assert table["rows"] == expected, attributes


@pytest.fixture(params=["", "fmi3_"], ids=["fmi2", "fmi3"])
def vehicle_package_path(request):
    """The vehicle's FMI 2.0 package, then its FMI 3.0 one: both have the vehicle's page."""
    return request.getfixturevalue(f"{request.param}fmu_path")


def test_the_vehicle_page_has_the_readmes_validation_table_and_its_figure(vehicle_package_path):
    files, page, _ = read(vehicle_package_path)
    validation = [t for t in page.tables if t["attributes"].get("data-section") == "Validation against the study"]
    assert len(validation) == 1 and validation[0]["attributes"]["data-source"] == "README.md"
    readme = markdown_table("README.md", "Validation against the study", 1)
    assert validation[0]["rows"] == readme and len(readme) == 16, "the header and 3 roads × 5 characteristics"
    assert readme[0] == ["road", "characteristic", "unit", "FMU", "ADAMS/CAR", "deviation"]
    figures = [value for tag, _, value in page.links if tag == "img" and not value.startswith("../")]
    assert figures == ["double_bump.png"], "a figure of documentation/ (the FMI 3.0 icon is beside it)"
    assert files["documentation/double_bump.png"] == (ROOT / "docs/double_bump.png").read_bytes()


def test_the_fmi3_page_is_fmi3s_with_its_token_arrays_terminals_and_icon(fmi3_fmu_path):
    files, page, root = read(fmi3_fmu_path)
    header = dict(page.table("model-description-table"))
    assert root.get("fmiVersion") == "3.0" and header["fmiVersion"] == "3.0"
    token = root.get("instantiationToken")
    assert header["instantiationToken"] == token and re.fullmatch(r"\{[0-9a-f-]{36}\}", token), token
    assert "guid" not in header, "FMI 3.0 has no GUID"
    _, *rows = page.table("variables-table")
    by_name = {row[0]: row for row in rows}
    # The variables only FMI 3.0 has (issue #15's design): the independent time, the linear
    # mode's arrays with their sizes (row-major, outermost first), the event indicators.
    sizes = {"A": "8 × 8", "B": "8 × 6", "C": "25 × 8", "D": "25 × 6", "y0": "25", "omega_n": "4", "zeta": "4"}
    shown = variables(root)
    assert {name: shown[name][4] for name in sizes} == sizes
    assert shown["omega_n"][2:4] == ("rad/s", "Hz") and shown["zeta"][2] == "1"
    assert shown["time"][:2] == ("0", "independent")
    events = [name for name in by_name if name.startswith("event_")]
    assert events == ["event_F_lin_l", "event_F_lin_r", "event_delta_t_l", "event_delta_t_r", "event_sigma_j_l",
                      "event_sigma_j_r", "event_sigma_r_l", "event_sigma_r_r"]
    assert [shown[name][:2] for name in events] == [(str(401 + i), "local") for i in range(8)]
    # Every terminal of the package's terminalsAndIcons.xml, with its members' variables.
    expected = []
    for terminal in ET.fromstring(files[TERMINALS]).iterfind("Terminals/Terminal"):
        members = [(m.get("memberName") or m.get("variableName"), m.get("variableName"))
                   for m in terminal.iterfind("TerminalMemberVariable")]
        text = ", ".join(variable if member == variable else f"{member} = {variable}" for member, variable in members)
        expected.append([terminal.get("name"), terminal.get("matchingRule"), text, terminal.get("description")])
    assert page.table("terminals-table")[1:] == expected and len(expected) == 4
    assert expected[0][:3] == ["leftWheel", "plug", "z0l, dz0l"]
    icons = [value for tag, _, value in page.links if tag == "img" and "terminalsAndIcons/" in value]
    assert icons == ["../terminalsAndIcons/icon.svg"], "the FMU's own icon, not a copy in documentation/"
