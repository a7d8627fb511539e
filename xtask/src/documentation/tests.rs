use std::path::{Path, PathBuf};

use super::markdown::{inline, table};
use super::model_description::{Dimension, Version};
use super::{entries, escape, model_description, page, terminals, File, LICENCES};
use crate::fmus::{Fmu, FMUS};
use crate::workspace::{read, workspace_root};

const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Tiny &amp; &lt;small&gt;" guid="{1}" description="A &quot;tiny&quot; model">
  <CoSimulation modelIdentifier="Tiny" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="1"/>
  <UnitDefinitions>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions><SimpleType name="Angle"><Real unit="rad" displayUnit="deg"/></SimpleType></TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="1" causality="input" description="in &lt;put&gt;"><Real unit="rad" displayUnit="deg" start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output"><Real declaredType="Angle"/></ScalarVariable>
    <ScalarVariable name="a" valueReference="3" causality="output"><Real unit="m/s2"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="4" causality="parameter" variability="fixed"><Integer start="2" min="1" max="4"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="5" causality="parameter" variability="tunable" initial="exact"><Boolean start="true"/></ScalarVariable>
    <ScalarVariable name="lifted" valueReference="6" causality="output" variability="discrete"><Boolean/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="2" dependencies=""/><Unknown index="3" dependencies="1"/><Unknown index="6" dependencies="1"/></Outputs></ModelStructure>
</fmiModelDescription>"#;

/// FMI 3.0's spelling of much the same: variables named by their type element, units through a
/// `Float64Type`, arrays with fixed and structural-parameter dimensions, ModelStructure by value
/// reference; and terminals (nested, a member named apart from its variable).
const XML3: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Tiny3" instantiationToken="{tok-3}">
  <ModelExchange modelIdentifier="Tiny3" providesAdjointDerivatives="true"/>
  <CoSimulation modelIdentifier="Tiny3" providesIntermediateUpdate="true" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/><DisplayUnit name="Hz" factor="0.15915494309189535"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions><Float64Type name="Frequency" unit="rad/s" displayUnit="Hz" nominal="10" min="0"/></TypeDefinitions>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="1" causality="input" unit="m" start="0"/>
    <Int32 name="n" valueReference="2" causality="structuralParameter" variability="fixed" start="3" min="1" max="9"/>
    <Float64 name="w" valueReference="5" causality="calculatedParameter" variability="tunable" declaredType="Frequency"><Dimension start="4"/></Float64>
    <Float64 name="w_deg" valueReference="9" causality="output" declaredType="Frequency" displayUnit="deg/s" min="-1"/>
    <Float64 name="M" valueReference="6" causality="output" description="2 &#215; n"><Dimension start="2"/><Dimension valueReference="2"/></Float64>
    <Boolean name="flag" valueReference="7" causality="output"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="6" dependencies="1"/>
    <Output valueReference="7"/>
    <InitialUnknown valueReference="5" dependencies="2"/>
  </ModelStructure>
</fmiModelDescription>"#;

const TERMINALS3: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiTerminalsAndIcons fmiVersion="3.0"><Terminals>
  <Terminal name="bus" matchingRule="bus" description="all &amp; more">
    <TerminalMemberVariable variableName="u" memberName="u" variableKind="signal"/>
    <Terminal name="inner" matchingRule="plug"><TerminalMemberVariable variableName="M" memberName="matrix" variableKind="signal"/>
      <TerminalStreamMemberVariable inStreamMemberName="h_in" outStreamMemberName="h_out" inStreamVariableName="w_deg" outStreamVariableName="u"/></Terminal>
    <TerminalMemberVariable variableName="flag" variableKind="signal"/>
  </Terminal>
</Terminals></fmiTerminalsAndIcons>"#;

/// A folder of its own under the system's temporary folder, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str, files: &[(&str, &str)]) -> Self {
        let dir = std::env::temp_dir().join(format!("xtask-documentation-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        for (file, text) in files {
            let path = dir.join(file);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, text).unwrap();
        }
        Scratch(dir)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn tiny_page(fragment: &str, dir: &Path) -> Result<(String, Vec<(String, PathBuf)>), String> {
    let md = model_description::parse(XML).unwrap();
    page(&md, fragment, &dir.join("fmu/documentation"), dir, "fmu/documentation")
}

#[test]
fn escaping_covers_every_character_html_treats_specially() {
    assert_eq!(escape(r#"a < b && c > "d" 'e'"#), "a &lt; b &amp;&amp; c &gt; &quot;d&quot; &#39;e&#39;");
    assert_eq!(escape("z̈_v − θ, 1e-3 µs"), "z̈_v − θ, 1e-3 µs");
    assert_eq!(
        inline(r"max \|z_a\| `<b>` **8.33** a\*b & c"),
        "max |z_a| <code>&lt;b&gt;</code> <strong>8.33</strong> a*b &amp; c"
    );
}

#[test]
fn a_markdown_table_is_taken_from_its_own_section_past_code_blocks() {
    let text = "# Top\n| x |\n|---|\n| 0 |\n\n## Wanted\n\n```sh\n# not a heading\n| not | a table |\n```\n\
                | a | b |\n|:---|---:|\n| `c` | 1 \\| 2 |\n\ntext\n\n| second |\n|:-:|\n| 3 |\n\n### Inside\n| third |\n|---|\n| 4 |\n\
                ## Next\n| x |\n|---|\n| 5 |\n";
    let first = table(text, "Wanted", 1).unwrap();
    assert_eq!(first.rows, [vec!["a", "b"], vec!["`c`", "1 \\| 2"]]);
    assert_eq!(first.alignments, ["left", "right"]);
    assert_eq!(table(text, "Wanted", 2).unwrap().alignments, ["center"]);
    assert_eq!(table(text, "Wanted", 3).unwrap().rows[1], ["4"], "a subsection is part of its section");
    assert!(table(text, "Wanted", 4).unwrap_err().contains("has 3 table(s)"));
    assert!(table(text, "Missing", 1).unwrap_err().contains("no section"));
    assert!(table("## S\n| a |\n| b |\n", "S", 1).unwrap_err().contains("not a separator"));
}

#[test]
fn the_page_shows_every_variable_with_its_units_flags_and_the_markdown_table() {
    let dir = Scratch::new(
        "page",
        &[
            ("README.md", "## Numbers\n| road | max |\n|---|---:|\n| bump | 7.2 |\n"),
            ("fmu/documentation/fig.svg", "<svg/>"),
        ],
    );
    let fragment = "<p>Hi&nbsp;<b>there</b><br/></p><!-- a note --><fmu-variables/><fmu-capabilities/>\
                    <markdown-table file=\"../../README.md\" section=\"Numbers\"/><img src=\"fig.svg\" alt=\"a\"/><td/>";
    let (html, files) = tiny_page(fragment, &dir.0).unwrap();
    assert_eq!(files, [("fig.svg".to_string(), dir.0.join("fmu/documentation/fig.svg").canonicalize().unwrap())]);
    assert!(
        html.contains("<h1>Tiny &amp; &lt;small&gt;</h1>") && html.contains("<p>A &quot;tiny&quot; model</p>"),
        "{html}"
    );
    assert!(html.contains("<p>Hi&nbsp;<b>there</b><br></p>") && !html.contains("a note") && html.contains("<td></td>"));
    let row = |name: &str| {
        html.lines().find(|l| l.contains(&format!("<code>{name}</code>"))).unwrap_or_else(|| panic!("{name}: {html}"))
    };
    assert!(row("u").contains(r##"<a href="#unit-1">rad</a></td><td>deg</td>"##), "{}", row("u"));
    assert!(row("u").contains("in &lt;put&gt;"));
    assert!(
        row("y").contains(r##"<a href="#unit-1">rad</a></td><td>deg</td><td>none</td>"##),
        "declaredType: {}",
        row("y")
    );
    assert!(row("a").contains(r##"<a href="#variable-1">u</a>"##), "{}", row("a"));
    assert!(row("n").contains("<td>fixed</td><td></td><td>Integer</td><td>2</td><td>1 … 4</td>"), "{}", row("n"));
    // A Boolean shows its type and start, and no range or unit.
    let on = "<td>tunable</td><td>exact</td><td>Boolean</td><td>true</td><td></td><td></td><td></td><td></td>";
    assert!(row("on").contains(on), "{}", row("on"));
    let lifted = r##"<td>discrete</td><td></td><td>Boolean</td><td></td><td></td><td></td><td></td><td><a href="#variable-1">u</a></td>"##;
    assert!(row("lifted").contains(lifted), "{}", row("lifted"));
    assert!(html
        .contains("<tr id=\"unit-1\"><td>rad</td><td>rad</td><td>deg: factor 57.29577951308232, offset 0</td></tr>"));
    assert!(html.contains("<td><code>maxOutputDerivativeOrder</code></td><td>1</td>"));
    assert!(html.contains("<td><code>canGetAndSetFMUstate</code></td><td>false (left out: the default)</td>"));
    assert!(html.contains("<th>what it means (FMI 2.0)</th>") && !html.contains("fmi3"));
    assert!(
        !html.contains("<th>dimensions</th>") && !html.contains("id=\"terminals\""),
        "FMI 2.0 has no arrays, no terminals"
    );
    assert!(html.contains(r#"data-source="README.md" data-section="Numbers" data-index="1""#));
    assert!(html.contains(r#"<td style="text-align:right">7.2</td>"#));
    assert!(html.contains(r#"<img src="fig.svg" alt="a">"#));
    for (_, name) in LICENCES {
        assert!(html.contains(&format!("<a href=\"{name}\">")), "{name}");
    }
}

#[test]
fn a_page_must_place_the_generated_tables_once_and_link_only_files_inside_the_fmu() {
    let dir = Scratch::new(
        "links",
        &[("fmu/documentation/a.png", "x"), ("other/a.png", "y"), ("fmu/documentation/index.html", "z")],
    );
    let with = |extra: &str| tiny_page(&format!("<fmu-variables/><fmu-capabilities/>{extra}"), &dir.0);
    assert!(tiny_page("<fmu-variables/>", &dir.0).unwrap_err().contains("<fmu-capabilities/> 0 times"));
    assert!(with("<fmu-variables/>").unwrap_err().contains("2 times"));
    assert!(with("<fmu-variables></fmu-variables>").unwrap_err().contains("write it empty"));
    for link in ["https://example.org/x.png", "/etc/passwd", "mailto:a@b", "a.png?x=1", "missing.png"] {
        assert!(with(&format!("<a href=\"{link}\">x</a>")).is_err(), "{link}");
    }
    assert!(with("<img src=\"a.png\"/><img src=\"../../other/a.png\"/>")
        .unwrap_err()
        .contains("both be documentation/a.png"));
    assert!(with("<a href=\"index.html\">x</a>").unwrap_err().contains("the generator's own"));
    let outside = std::env::temp_dir().join(format!("xtask-outside-{}.png", std::process::id()));
    std::fs::write(&outside, "w").unwrap();
    let escape = format!("<img src=\"{}\"/>", "../".repeat(12) + outside.strip_prefix("/").unwrap().to_str().unwrap());
    assert!(with(&escape).unwrap_err().contains("outside the workspace"), "{escape}");
    std::fs::remove_file(&outside).unwrap();
    assert!(with("<p>unclosed").is_err() && with("<p></b>").is_err());
    let (html, files) =
        with("<a href=\"#variables\">v</a><a href=\"a.png#top\">t</a><a href=\"./a.png\">u</a>").unwrap();
    assert!(html.contains(r##"<a href="#variables">v</a><a href="a.png#top">t</a><a href="a.png">u</a>"##));
    assert_eq!(files.len(), 1);
}

/// Each package's files but its binaries as the sources give them (name in the FMU, bytes): the
/// FMI 2.0 modelDescription.xml beside the FMU's page, and for the vehicle's FMI 3.0 package the
/// files of `modelDescription/fmi3/` (the model-description crate packages them as they are, but
/// for the instantiation token it fills in).
fn packages() -> Vec<(&'static Fmu, Vec<File>)> {
    let root = workspace_root();
    let mut packages = Vec::new();
    for fmu in FMUS {
        let xml = read(&root.join(fmu.documentation).parent().unwrap().join("modelDescription.xml")).unwrap();
        packages.push((fmu, vec![("modelDescription.xml".to_string(), xml)]));
        if fmu.fmi3.is_some() {
            let source = root.join("modelDescription/fmi3");
            let files = [
                ("modelDescription.xml", "modelDescription.xml"),
                (terminals::FILE, "terminalsAndIcons.xml"),
                ("terminalsAndIcons/icon.png", "icon.png"),
                ("terminalsAndIcons/icon.svg", "icon.svg"),
            ];
            packages
                .push((fmu, files.map(|(name, file)| (name.to_string(), read(&source.join(file)).unwrap())).into()));
        }
    }
    packages
}

#[test]
fn every_packages_page_is_built_from_its_own_files_and_names_every_variable() {
    let packages = packages();
    assert_eq!(packages.len(), FMUS.len() + 1, "the vehicle's FMI 3.0 package is among them");
    for (fmu, package) in &packages {
        let files = entries(fmu, package).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(files[0].0, "documentation/index.html");
        let html = String::from_utf8(files[0].1.clone()).unwrap();
        let md = model_description::parse(std::str::from_utf8(&package[0].1).unwrap()).unwrap();
        for variable in &md.variables {
            assert!(
                html.contains(&format!("<code>{}</code>", escape(variable.name()))),
                "{}: {}",
                fmu.model_identifier,
                variable.name()
            );
        }
        let fmi3 = md.version == Version::Fmi3;
        assert_eq!(
            html.contains("<h3 id=\"terminals\">"),
            fmi3,
            "{}: the terminals are FMI 3.0's",
            fmu.model_identifier
        );
        assert_eq!(html.contains("src=\"../terminalsAndIcons/icon.svg\""), fmi3, "{}: the icon", fmu.model_identifier);
        for (_, name) in LICENCES {
            assert!(files.iter().any(|(n, _)| *n == format!("documentation/{name}")), "{name}");
        }
        assert_eq!(entries(fmu, package).unwrap(), files, "the same files give the same bytes");
    }
}

/// The page of [`XML3`] with [`TERMINALS3`] and an icon, around nothing but the generated tables.
fn tiny3_page() -> String {
    let mut md = model_description::parse(XML3).unwrap();
    md.terminals = terminals::parse(TERMINALS3, &md).unwrap();
    md.icon = Some("terminalsAndIcons/icon.png".to_string());
    let dir = Scratch::new("fmi3", &[]);
    let (html, files) = page(&md, "<fmu-variables/><fmu-capabilities/>", &dir.0, &dir.0, "fmu").unwrap();
    assert!(files.is_empty());
    html
}

/// The cells of the row of `name` in the variables table, from the type on: type, dimensions,
/// start, range, unit, display unit, depends directly on.
fn cells_from_type<'a>(html: &'a str, name: &str) -> &'a str {
    let row = html.lines().find(|l| l.contains(&format!("<td><code>{name}</code></td>"))).unwrap();
    let from =
        row.find("<td>Float64</td>").or_else(|| row.find("<td>Int32</td>")).or_else(|| row.find("<td>Boolean</td>"));
    &row[from.unwrap_or_else(|| panic!("{name}: {row}"))..]
}

#[test]
fn an_fmi3_description_is_read_with_its_arrays_declared_types_and_value_references() {
    let md = model_description::parse(XML3).unwrap();
    assert_eq!(md.version, Version::Fmi3);
    let names: Vec<&str> = md.variables.iter().map(|v| v.name()).collect();
    assert_eq!(names, ["time", "u", "n", "w", "w_deg", "M", "flag"]);
    let w = &md.variables[3];
    assert_eq!((w.kind.as_str(), &w.dimensions[..]), ("Float64", &[Dimension::Size("4".into())][..]));
    assert_eq!(md.variables[5].dimensions, [Dimension::Size("2".into()), Dimension::Of(3)], "VR 2 is n, the 3rd");
    // The declared type gives what the variable leaves out; what it writes wins.
    assert_eq!(
        (md.unit(w), md.display_unit(w), md.type_attribute(w, "nominal")),
        (Some("rad/s"), Some("Hz"), Some("10"))
    );
    let w_deg = &md.variables[4];
    assert_eq!((md.unit(w_deg), md.display_unit(w_deg)), (Some("rad/s"), Some("deg/s")));
    assert_eq!(md.type_attribute(w_deg, "min"), Some("-1"));
    // Output dependencies are value references: M's "1" is u (index 2), not the first variable.
    assert_eq!(md.variables[5].dependencies, Some(Some(vec![2])));
    assert_eq!(md.variables[4].dependencies, Some(Some(vec![])));
    assert_eq!(md.variables[6].dependencies, Some(None), "listed without dependencies: every known");
    assert_eq!(md.variables[3].dependencies, None, "an InitialUnknown is no output");
    assert_eq!(md.co_simulation.as_deref().map(|a| a.len()), Some(3));

    let html = tiny3_page();
    assert!(html.contains("<tr><th>instantiationToken</th><td>{tok-3}</td></tr>") && !html.contains("guid"), "{html}");
    assert!(html.contains(r#"<img src="../terminalsAndIcons/icon.png""#), "the icon is the FMU's own file");
    assert!(html.contains(
        "<p>Every variable of modelDescription.xml, in its order: 1 inputs, 3 outputs, 0 parameters, 3 local or independent, 7 in all."
    ));
    assert!(html.contains("<th>type</th><th>dimensions</th><th>start</th>"));
    let rad_s = r##"<a href="#unit-2">rad/s</a>"##;
    assert_eq!(
        cells_from_type(&html, "w"),
        format!("<td>Float64</td><td>4</td><td></td><td>≥ 0</td><td>{rad_s}</td><td>Hz</td><td></td><td></td></tr>")
    );
    assert!(cells_from_type(&html, "w_deg").starts_with(&format!(
        "<td>Float64</td><td></td><td></td><td>≥ -1</td><td>{rad_s}</td><td>deg/s</td><td>none</td>"
    )));
    let m = concat!(
        r##"<td>Float64</td><td>2 × <a href="#variable-3">n</a></td><td></td><td></td><td></td><td></td>"##,
        r##"<td><a href="#variable-2">u</a></td><td>2 × n</td>"##
    );
    assert!(cells_from_type(&html, "M").starts_with(m), "{}", cells_from_type(&html, "M"));
    assert!(cells_from_type(&html, "n").starts_with("<td>Int32</td><td></td><td>3</td><td>1 … 9</td>"));
    // No variability written: continuous for a Float64, discrete for any other type (FMI 3.0).
    assert!(html.contains("<td><code>u</code></td><td>1</td><td>input</td><td>continuous</td>"));
    assert!(html.contains("<td><code>flag</code></td><td>7</td><td>output</td><td>discrete</td>"));
    assert!(
        cells_from_type(&html, "flag").contains("<td>every input (ModelStructure lists none: all are assumed)</td>")
    );

    assert!(html.contains(concat!(
        r##"<tr><td><code>bus</code></td><td>bus</td><td><a href="#variable-2">u</a>, <a href="#variable-7">flag</a></td>"##,
        "<td>all &amp; more</td></tr>"
    )));
    let inner = concat!(
        r##"<tr><td><code>bus.inner</code></td><td>plug</td><td>matrix = <a href="#variable-6">M</a>, "##,
        r##"h_in = <a href="#variable-5">w_deg</a>, h_out = <a href="#variable-2">u</a></td><td></td></tr>"##
    );
    assert!(html.contains(inner), "nested, named apart from its variable, a stream member is two");

    assert!(html.contains("<th>what it means (FMI 3.0)</th>") && !html.contains("FMI 2.0"));
    let flag = |key: &str, value: &str| format!("<td><code>{key}</code></td><td>{value}</td>");
    assert!(html.contains(&flag("providesAdjointDerivatives", "true")));
    assert!(html.contains(&flag("needsCompletedIntegratorStep", "false (left out: the default)")));
    assert!(html.contains(&flag("mightReturnEarlyFromDoStep", "false (left out: the default)")));
    assert!(html.contains(&flag("recommendedIntermediateInputSmoothness", "0 (left out: the default)")));
    assert!(html.contains(&flag("fixedInternalStepSize", "none (left out)")), "no default: the FMU has none");
    assert!(!html.contains("canGetAndSetFMUstate") && !html.contains("canInterpolateInputs"), "FMI 2.0's flags");
}

#[test]
fn an_fmi3_description_or_its_terminals_naming_what_is_not_there_are_refused() {
    let edited = |from: &str, to: &str| {
        assert!(XML3.contains(from), "{from}");
        model_description::parse(&XML3.replacen(from, to, 1))
    };
    assert!(edited("fmiVersion=\"3.0\"", "fmiVersion=\"1.0\"").unwrap_err().contains("neither 2.0 nor 3.0"));
    assert!(edited("dependencies=\"1\"", "dependencies=\"3\"").unwrap_err().contains("value reference \"3\""));
    assert!(edited("<Output valueReference=\"7\"/>", "<Output valueReference=\"8\"/>").unwrap_err().contains("\"8\""));
    assert!(edited("<Dimension valueReference=\"2\"/>", "<Dimension valueReference=\"4\"/>").is_err());
    assert!(edited("<Dimension start=\"4\"/>", "<Dimension/>").unwrap_err().contains("a Dimension of w"));
    assert!(edited("<Boolean name", "<Real name").unwrap_err().contains("no FMI 3.0 variable"), "FMI 2.0's Real");
    // FMI 2.0's spelling is not read in an FMI 3.0 file.
    let fmi2_as_3 = XML.replacen("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"", 1);
    assert!(model_description::parse(&fmi2_as_3).unwrap_err().contains("ScalarVariable"));

    let md = model_description::parse(XML3).unwrap();
    let terminals = |from: &str, to: &str| {
        assert!(TERMINALS3.contains(from), "{from}");
        terminals::parse(&TERMINALS3.replacen(from, to, 1), &md)
    };
    assert!(terminals("variableName=\"M\"", "variableName=\"N\"").unwrap_err().contains("bus.inner's member N"));
    assert!(terminals(" variableName=\"u\"", "").unwrap_err().contains("has no variableName"));
    assert!(terminals("fmiVersion=\"3.0\"", "fmiVersion=\"2.0\"").is_err());
}
