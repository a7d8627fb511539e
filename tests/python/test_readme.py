"""What README.md says of the repository's own files, checked against them: the line counts in
"Adding an FMU" and that every path the architecture tree names exists."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text(encoding="utf-8")


def test_the_line_counts_of_adding_an_fmu_are_the_files():
    section = README.split("### Adding an FMU", 1)[1].split("\n### ", 1)[0]
    rows = re.findall(r"^\| `([^`]+)` \| (\d+) \|", section, flags=re.M)
    assert len(rows) >= 10, section
    for path, lines in rows:
        actual = len((ROOT / path).read_text(encoding="utf-8").splitlines())
        assert actual == int(lines), f"{path}: the README says {lines} lines, it has {actual}"


def test_every_folder_of_the_architecture_tree_exists():
    tree = README.split("## Architecture", 1)[1].split("```", 2)[1]
    folders = re.findall(r"^([\w./-]+/)\s", tree, flags=re.M)
    assert "crates/fmi-layer/" in folders and "skyhook/" in folders, folders
    for folder in folders:
        assert (ROOT / folder).is_dir(), f"the README's architecture names {folder}, which does not exist"
