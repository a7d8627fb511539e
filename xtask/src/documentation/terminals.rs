//! What the page shows of an FMI 3.0 package's `terminalsAndIcons/terminalsAndIcons.xml`: each
//! terminal with its members, the variables one connection joins.

use super::model_description::{attribute, walk, Attributes, ModelDescription};
use crate::workspace::Result;

/// Where FMI 3.0 puts the terminals and the icon in the FMU.
pub const FILE: &str = "terminalsAndIcons/terminalsAndIcons.xml";
/// The icon's files in the FMU, the one the page shows first: the SVG scales, the PNG is there
/// whenever an icon is.
pub const ICONS: [&str; 2] = ["terminalsAndIcons/icon.svg", "terminalsAndIcons/icon.png"];

#[derive(Debug)]
pub struct Terminal {
    /// Its name, after those of the terminals it is nested in: `outer.inner`.
    pub name: String,
    /// Of the `Terminal`: matchingRule, terminalKind, description, …
    pub attributes: Attributes,
    /// Each member's name and the 1-based index of its variable, in the file's order.
    pub members: Vec<(String, usize)>,
}

/// The terminals of `xml`, their members checked against the variables of `md`.
pub fn parse(xml: &str, md: &ModelDescription) -> Result<Vec<Terminal>> {
    let mut terminals: Vec<Terminal> = Vec::new();
    walk(xml, FILE, |ancestors, name, attributes| {
        // The names of the terminals around this element, outermost first.
        let mut path: Vec<&str> = ancestors
            .iter()
            .filter(|(element, _)| element == "Terminal")
            .map(|(_, attributes)| attribute(attributes, "name").unwrap_or(""))
            .collect();
        let members = match (ancestors.last().map(|(n, _)| n.as_str()), name) {
            (None, "fmiTerminalsAndIcons") if attribute(&attributes, "fmiVersion") == Some("3.0") => return Ok(()),
            (None, _) => return Err(format!("{FILE}: the root is not an fmiTerminalsAndIcons of FMI 3.0")),
            (Some("Terminals" | "Terminal"), "Terminal") => {
                path.push(attribute(&attributes, "name").ok_or(format!("{FILE}: a Terminal has no name"))?);
                terminals.push(Terminal { name: path.join("."), attributes, members: Vec::new() });
                return Ok(());
            }
            (Some("Terminal"), "TerminalMemberVariable") => vec![("memberName", "variableName")],
            (Some("Terminal"), "TerminalStreamMemberVariable") => {
                vec![("inStreamMemberName", "inStreamVariableName"), ("outStreamMemberName", "outStreamVariableName")]
            }
            _ => return Ok(()),
        };
        let owner = path.join(".");
        let terminal =
            terminals.iter_mut().rev().find(|t| t.name == owner).ok_or(format!("{FILE}: {name} outside a Terminal"))?;
        for (member_key, variable_key) in members {
            let variable = attribute(&attributes, variable_key)
                .ok_or_else(|| format!("{FILE}: a {name} of the terminal {owner} has no {variable_key}"))?;
            let index = md.index_of(variable).ok_or_else(|| {
                format!("{FILE}: the terminal {owner}'s member {variable} is no variable of modelDescription.xml")
            })?;
            terminal.members.push((attribute(&attributes, member_key).unwrap_or(variable).to_string(), index));
        }
        Ok(())
    })?;
    Ok(terminals)
}
