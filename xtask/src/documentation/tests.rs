use std::path::{Path, PathBuf};

use super::markdown::{inline, table};
use super::{entries, escape, model_description, page, LICENCES};
use crate::fmus::FMUS;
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

#[test]
fn every_fmus_page_is_built_from_its_own_files_and_names_every_variable() {
    let root = workspace_root();
    for fmu in FMUS {
        let xml_path = root.join(fmu.documentation).parent().unwrap().join("modelDescription.xml");
        let xml = read(&xml_path).unwrap();
        let files = entries(fmu, &xml).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(files[0].0, "documentation/index.html");
        let html = String::from_utf8(files[0].1.clone()).unwrap();
        for variable in model_description::parse(std::str::from_utf8(&xml).unwrap()).unwrap().variables {
            assert!(
                html.contains(&format!("<code>{}</code>", escape(variable.name()))),
                "{}: {}",
                fmu.model_identifier,
                variable.name()
            );
        }
        for (_, name) in LICENCES {
            assert!(files.iter().any(|(n, _)| *n == format!("documentation/{name}")), "{name}");
        }
        assert_eq!(entries(fmu, &xml).unwrap(), files, "the same files give the same bytes");
    }
}
