//! `documentation/` inside each FMU, generated at packaging: `index.html`, the files it links to,
//! and the workspace's licence files.
//!
//! The page is written from the packaged modelDescription.xml (FMI 2.0 or FMI 3.0, each package
//! its own: the FMI 3.0 package's page is FMI 3.0's, with its terminals and icon) and the FMU's
//! hand-written `page.html` (in its [`Fmu::documentation`] folder, beside the XML), which both of
//! an FMU's packages share: a header from the attributes of `fmiModelDescription` (with the icon),
//! then `page.html`, an XHTML fragment in which
//! - `<fmu-variables/>` becomes every variable with its unit and display unit (and an array's
//!   dimensions), the terminals with their members, and the unit definitions;
//!   `<fmu-capabilities/>` every attribute of `<ModelExchange>` and `<CoSimulation>`, the default
//!   experiment and the log categories (each must be there once);
//! - `<markdown-table file="…" section="…" index="N"/>` becomes the N-th table (default the first)
//!   of that section of a Markdown file, `file` relative to `page.html`: numbers the README states
//!   are packaged from the README, never copied (the table carries `data-source`, `data-section`,
//!   `data-index`, by which the tests compare it with the file);
//! - a local `href` or `src` (relative to `page.html`) is packaged as `documentation/<its name>`
//!   and pointed there; a link out of the FMU is refused, so the page works offline;
//!
//! and a footer with the licence. A new FMU's page is its own `page.html`, nothing here.

mod fragment;
mod markdown;
mod model_description;
mod tables;
mod terminals;
#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};

use crate::fmus::Fmu;
use crate::workspace::{escape, read, workspace_root, Result};
use model_description::{attribute, ModelDescription};

/// The hand-written part of each FMU's page, in its [`Fmu::documentation`] folder.
pub const PAGE: &str = "page.html";

/// The workspace's licence files (its `MIT OR Apache-2.0`): at the root, and as packaged in every
/// FMU's `documentation/` (as text, which every browser shows).
pub const LICENCES: [(&str, &str); 2] = [("LICENSE-MIT", "LICENSE-MIT.txt"), ("LICENSE-APACHE", "LICENSE-APACHE.txt")];

const STYLE: &str = "body{font-family:system-ui,sans-serif;max-width:72rem;margin:2rem auto;padding:0 1rem;\
line-height:1.45;color:#1b1b1b}h1{margin-bottom:.2rem}h2{margin-top:2.2rem;border-bottom:1px solid #ccc}\
table{border-collapse:collapse;margin:.8rem 0;font-size:.9rem}th,td{border:1px solid #ccc;padding:.25rem .5rem;\
vertical-align:top;text-align:left}th{background:#f2f2f2}tr.default td{color:#666}code{font-family:ui-monospace,\
monospace;font-size:.95em}figure{margin:1rem 0}figure img{max-width:100%;border:1px solid #ddd}\
figcaption{font-size:.9rem;color:#444}footer{margin-top:3rem;border-top:1px solid #ccc;font-size:.9rem;color:#444}";

/// A file of an FMU: its name there, its bytes.
pub type File = (String, Vec<u8>);

/// The files of `documentation/` for a package of `fmu` whose files but its binaries are
/// `package`: its modelDescription.xml, FMI 2.0 or FMI 3.0, and FMI 3.0's terminals and icon.
/// `index.html` first, in a fixed order.
pub fn entries(fmu: &Fmu, package: &[File]) -> Result<Vec<File>> {
    let context = |e: String| format!("{}'s documentation: {e}", fmu.model_identifier);
    let file = |name: &str| package.iter().find(|(n, _)| n == name).map(|(_, bytes)| bytes);
    let text = |name: &str, bytes: &[u8]| {
        std::str::from_utf8(bytes).map(str::to_string).map_err(|e| context(format!("{name}: {e}")))
    };
    let xml = file("modelDescription.xml").ok_or_else(|| context("the package has no modelDescription.xml".into()))?;
    let mut md = model_description::parse(&text("modelDescription.xml", xml)?).map_err(context)?;
    if let Some(xml) = file(terminals::FILE) {
        md.terminals = terminals::parse(&text(terminals::FILE, xml)?, &md).map_err(context)?;
    }
    md.icon = terminals::ICONS.into_iter().find(|icon| file(icon).is_some()).map(str::to_string);
    let root = workspace_root();
    let folder = root.join(fmu.documentation);
    let fragment = String::from_utf8(read(&folder.join(PAGE))?).map_err(|e| context(format!("{PAGE}: {e}")))?;
    let (html, files) =
        page(&md, &fragment, &folder, &root, fmu.documentation).map_err(|e| context(format!("{PAGE}: {e}")))?;
    let mut entries = vec![("documentation/index.html".to_string(), html.into_bytes())];
    for (name, path) in files {
        entries.push((format!("documentation/{name}"), read(&path)?));
    }
    for (source, name) in LICENCES {
        entries.push((format!("documentation/{name}"), read(&root.join(source))?));
    }
    Ok(entries)
}

/// `index.html` from the model description and the hand-written `fragment` (in `folder`, shown as
/// `shown_folder`), and the files it links to; Markdown files are named from `root`.
fn page(
    md: &ModelDescription,
    fragment: &str,
    folder: &Path,
    root: &Path,
    shown_folder: &str,
) -> Result<(String, Vec<(String, PathBuf)>)> {
    let mut reserved = vec!["index.html"];
    reserved.extend(LICENCES.iter().map(|(_, name)| *name));
    let (mut variables, mut capabilities) = (0, 0);
    let body = fragment::body(fragment, folder, root, &reserved, |name, attributes| match name {
        "fmu-variables" => {
            variables += 1;
            Ok(Some(tables::variables(md)))
        }
        "fmu-capabilities" => {
            capabilities += 1;
            Ok(Some(tables::capabilities(md)))
        }
        "markdown-table" => markdown_table(attributes, folder, root).map(Some),
        _ => Ok(None),
    })?;
    if (variables, capabilities) != (1, 1) {
        return Err(format!(
            "<fmu-variables/> is there {variables} times and <fmu-capabilities/> {capabilities} times, not once each"
        ));
    }
    let text = |key: &str| escape(attribute(&md.attributes, key).unwrap_or(""));
    let mut html = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{name}: FMU documentation</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<header>\n\
         {icon}<h1>{name}</h1>\n<p>{description}</p>\n<table id=\"model-description-table\">\n",
        name = text("modelName"),
        description = text("description"),
        // The icon is the FMU's own file, beside documentation/.
        icon = md.icon.as_ref().map_or(String::new(), |icon| format!(
            "<img src=\"../{}\" alt=\"The FMU's icon\" width=\"96\" style=\"float:right\">\n",
            escape(icon)
        )),
    );
    for (key, value) in md.attributes.iter().filter(|(key, _)| key != "description") {
        html.push_str(&format!("<tr><th>{}</th><td>{}</td></tr>\n", escape(key), escape(value)));
    }
    html.push_str("</table>\n</header>\n<main>\n");
    html.push_str(&body.html);
    let licences: Vec<String> = LICENCES.iter().map(|(_, name)| format!("<a href=\"{name}\">{name}</a>")).collect();
    html.push_str(&format!(
        "\n</main>\n<footer>\n<p>Licence: {}; the licence texts: {}.</p>\n<p>Generated when the FMU was packaged, \
         from its modelDescription.xml{} and the workspace's <code>{}/{PAGE}</code>.</p>\n</footer>\n</body>\n</html>\n",
        text("license"),
        licences.join(", "),
        if md.terminals.is_empty() { String::new() } else { format!(", {}", terminals::FILE) },
        escape(shown_folder),
    ));
    Ok((html, body.files))
}

/// `<markdown-table file="…" section="…" index="N"/>` as an HTML table.
fn markdown_table(attributes: &model_description::Attributes, folder: &Path, root: &Path) -> Result<String> {
    let required = |key: &str| attribute(attributes, key).ok_or(format!("<markdown-table> needs {key}=\"…\""));
    let (file, section) = (required("file")?, required("section")?);
    let index = match attribute(attributes, "index") {
        Some(index) => index.parse().map_err(|_| format!("<markdown-table index={index:?}> is not a number"))?,
        None => 1,
    };
    let path = folder.join(file);
    let text = String::from_utf8(read(&path)?).map_err(|e| format!("{}: {e}", path.display()))?;
    let table = markdown::table(&text, section, index).map_err(|e| format!("{}: {e}", path.display()))?;
    let canonical = |p: &Path| p.canonicalize().map_err(|e| format!("{}: {e}", p.display()));
    let source = canonical(&path)?;
    let source = source.strip_prefix(canonical(root)?).map_err(|_| format!("{file} is outside the workspace"))?;
    let source = source.to_string_lossy().replace('\\', "/");
    let attributes = format!(
        " class=\"from-markdown\" data-source=\"{}\" data-section=\"{}\" data-index=\"{index}\"",
        escape(&source),
        escape(section)
    );
    Ok(markdown::to_html(&table, &attributes))
}
