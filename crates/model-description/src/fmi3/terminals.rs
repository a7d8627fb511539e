//! `terminalsAndIcons.xml` (FMI 3.0, section "Terminals and Icons"): every terminal member names
//! a variable of the model description, terminal names are unique among siblings, member names
//! unique within a terminal that matches by them; the FMU icon is the PNG FMI 3.0 names, with an
//! SVG optionally beside it.

use std::collections::BTreeSet;

use super::variables::Variables;
use super::Element;

/// The causalities FMI 3.0 allows for its predefined variable kinds and for stream members.
const CONNECTED: [&str; 4] = ["input", "output", "parameter", "calculatedParameter"];
/// FMI 3.0's predefined variable kinds (others, defined elsewhere, are not checked).
const PREDEFINED_KINDS: [&str; 3] = ["signal", "inflow", "outflow"];

/// `icons` are the icon files beside the sources.
pub(crate) fn check(
    terminals: Option<&Element>,
    fmi3: &Element,
    icons: &[&str],
    variables: &Variables,
    errors: &mut Vec<String>,
) {
    let Some(root) = terminals else {
        if !icons.is_empty() {
            errors.push(format!("{icons:?} without a terminalsAndIcons.xml, which places the icon"));
        }
        return;
    };
    if root.name != "fmiTerminalsAndIcons" {
        errors.push(format!("terminalsAndIcons.xml: the root is <{}>, not <fmiTerminalsAndIcons>", root.name));
    }
    if root.attribute("fmiVersion") != fmi3.attribute("fmiVersion") {
        errors.push("terminalsAndIcons.xml: its fmiVersion must be modelDescription.xml's".into());
    }
    let has_icon = root.child("GraphicalRepresentation").and_then(|g| g.child("Icon")).is_some();
    if (has_icon || icons.contains(&"icon.svg")) && !icons.contains(&"icon.png") {
        errors.push("the FMU icon needs icon.png beside terminalsAndIcons.xml (an icon.svg only as well)".into());
    }
    terminal_list("Terminals", root.grandchildren("Terminals"), variables, errors);
}

/// Sibling terminals (and whatever else `children` holds, which the schema governs).
fn terminal_list<'a>(
    path: &str,
    children: impl Iterator<Item = &'a Element>,
    variables: &Variables,
    errors: &mut Vec<String>,
) {
    let mut names = BTreeSet::new();
    for terminal in children.filter(|c| c.name == "Terminal") {
        let name = terminal.attribute("name").unwrap_or_default();
        let path = format!("{path}/{name}");
        if !names.insert(name) {
            errors.push(format!("terminal {path}: the name is a sibling's too"));
        }
        let by_member_name = matches!(terminal.attribute("matchingRule"), Some("plug" | "bus"));
        let mut member_names = BTreeSet::new();
        for member in &terminal.children {
            let names_variables: &[&str] = match member.name.as_str() {
                "TerminalMemberVariable" => &["variableName"],
                "TerminalStreamMemberVariable" => &["inStreamVariableName", "outStreamVariableName"],
                "TerminalGraphicalRepresentation" => {
                    errors.push(format!("terminal {path}: only the FMU's icon is packaged, no terminal icons"));
                    continue;
                }
                _ => continue,
            };
            let restricted = member.attribute("variableKind").is_none_or(|kind| PREDEFINED_KINDS.contains(&kind));
            for key in names_variables {
                let variable_name = member.attribute(key).unwrap_or_default();
                match variables.by_name(variable_name) {
                    None => errors.push(format!("terminal {path}: {key} {variable_name:?} names no variable")),
                    Some(v) if restricted && !CONNECTED.contains(&v.causality) => errors.push(format!(
                        "terminal {path}: {variable_name} is a {} variable; terminals connect only {}",
                        v.causality,
                        CONNECTED.join(", ")
                    )),
                    Some(_) => {}
                }
            }
            if by_member_name && member.name == "TerminalMemberVariable" {
                match member.attribute("memberName") {
                    None => errors.push(format!("terminal {path}: matching by member name, each member needs one")),
                    Some(member_name) if !member_names.insert(member_name) => {
                        errors.push(format!("terminal {path}: memberName {member_name} used twice"))
                    }
                    Some(_) => {}
                }
            }
        }
        terminal_list(&path, terminal.children.iter(), variables, errors);
    }
}

#[cfg(test)]
mod tests {
    use crate::fmi3::tests::{refused, sources};

    const U: &str = r#"<TerminalMemberVariable variableName="u" memberName="u" variableKind="signal"/>"#;

    #[test]
    fn every_member_names_a_variable() {
        refused(
            sources()
                .terminals(U, r#"<TerminalMemberVariable variableName="v" memberName="u" variableKind="signal"/>"#),
            r#"terminal Terminals/port: variableName "v" names no variable"#,
        );
        refused(
            sources().terminals(
                U,
                r#"<TerminalMemberVariable variableName="event_y" memberName="u" variableKind="signal"/>"#,
            ),
            "terminal Terminals/port: event_y is a local variable; terminals connect only",
        );
        // A kind defined elsewhere has its own rules.
        let vendor = r#"<TerminalMemberVariable variableName="event_y" memberName="u" variableKind="_vendor_probe"/>"#;
        assert!(sources().terminals(U, vendor).check().is_ok());
        let nested = r#"<Terminal name="inner" matchingRule="none"><TerminalStreamMemberVariable inStreamMemberName="a" outStreamMemberName="b" inStreamVariableName="u" outStreamVariableName="w"/></Terminal></Terminal>"#;
        refused(
            sources().terminals("</Terminal>", nested),
            r#"terminal Terminals/port/inner: outStreamVariableName "w" names no variable"#,
        );
    }

    #[test]
    fn names_are_unique_where_they_match() {
        refused(
            sources().terminals(U, r#"<TerminalMemberVariable variableName="u" variableKind="signal"/>"#),
            "terminal Terminals/port: matching by member name, each member needs one",
        );
        refused(
            sources()
                .terminals(U, r#"<TerminalMemberVariable variableName="u" memberName="y" variableKind="signal"/>"#),
            "terminal Terminals/port: memberName y used twice",
        );
        // By sequence, members need no names.
        let sequence = sources()
            .terminals(r#"matchingRule="plug""#, r#"matchingRule="sequence""#)
            .terminals(U, r#"<TerminalMemberVariable variableName="u" variableKind="signal"/>"#);
        assert!(sequence.check().is_ok());
        let twice = r#"</Terminal><Terminal name="port" matchingRule="none"/>"#;
        refused(sources().terminals("</Terminal>", twice), "terminal Terminals/port: the name is a sibling's too");
        refused(
            sources().terminals(
                "</Terminal>",
                r#"<TerminalGraphicalRepresentation x1="0" y1="0" x2="1" y2="1" iconBaseName="port"/></Terminal>"#,
            ),
            "terminal Terminals/port: only the FMU's icon is packaged",
        );
    }

    #[test]
    fn the_icon_is_the_png_fmi3_names() {
        refused(sources().icons(&[]), "the FMU icon needs icon.png");
        refused(sources().icons(&["icon.svg"]), "the FMU icon needs icon.png");
        assert!(sources().icons(&["icon.png", "icon.svg"]).check().is_ok());
        refused(sources().without_terminals(), r#"["icon.png"] without a terminalsAndIcons.xml"#);
        assert!(sources().without_terminals().icons(&[]).check().is_ok());
        refused(
            sources().terminals(r#"fmiVersion="3.0""#, r#"fmiVersion="3.1""#),
            "terminalsAndIcons.xml: its fmiVersion must be modelDescription.xml's",
        );
    }
}
