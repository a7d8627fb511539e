//! The parts of the page written from the model description alone: the variables with their
//! units, the unit definitions, and the capability flags with the default experiment and the log
//! categories.

use super::escape;
use super::model_description::{attribute, Dimension, ModelDescription, Variable, Version};

/// An attribute of an interface element: its name, its default when left out (empty: none), what
/// it means.
type Flag = (&'static str, &'static str, &'static str);

/// The attributes of a version's interface elements, in the order the page lists those left out:
/// the shared `first`, then each element's own, then the shared `last`.
struct Interfaces {
    first: &'static [Flag],
    model_exchange: &'static [Flag],
    co_simulation: &'static [Flag],
    last: &'static [Flag],
}

/// What FMI 2.0 and FMI 3.0 say alike.
const MODEL_IDENTIFIER: Flag = ("modelIdentifier", "", "the name of the library in binaries/<platform>/");
const ONCE_PER_PROCESS: Flag = ("canBeInstantiatedOnlyOncePerProcess", "false", "at most one instance per process");
const VARIABLE_STEP: Flag =
    ("canHandleVariableCommunicationStepSize", "false", "the communication step may change from step to step");

const FMI2: Interfaces = Interfaces {
    first: &[MODEL_IDENTIFIER, ("needsExecutionTool", "false", "needs a tool beside the master to run")],
    model_exchange: &[("completedIntegratorStepNotNeeded", "false", "fmi2CompletedIntegratorStep need not be called")],
    co_simulation: &[
        VARIABLE_STEP,
        (
            "canInterpolateInputs",
            "false",
            "takes input derivatives (fmi2SetRealInputDerivatives) and interpolates the inputs over the next step",
        ),
        ("maxOutputDerivativeOrder", "0", "the highest order fmi2GetRealOutputDerivatives gives"),
        ("canRunAsynchronuously", "false", "fmi2DoStep may return before the step is done (fmi2Pending)"),
    ],
    last: &[
        ONCE_PER_PROCESS,
        ("canNotUseMemoryManagementFunctions", "false", "ignores the master's allocateMemory and freeMemory"),
        ("canGetAndSetFMUstate", "false", "fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate: save and restore"),
        ("canSerializeFMUstate", "false", "fmi2SerializeFMUstate, fmi2DeSerializeFMUstate: a saved state as bytes"),
        (
            "providesDirectionalDerivative",
            "false",
            "fmi2GetDirectionalDerivative: partial derivatives of the outputs (and in Model Exchange of the state derivatives)",
        ),
    ],
};

/// FMI 3.0's, as its schema (fmi3InterfaceType.xsd) lists them.
const FMI3: Interfaces = Interfaces {
    first: &[
        MODEL_IDENTIFIER,
        ("needsExecutionTool", "false", "needs a tool beside the importer to run"),
        ONCE_PER_PROCESS,
        ("canGetAndSetFMUState", "false", "fmi3GetFMUState, fmi3SetFMUState, fmi3FreeFMUState: save and restore"),
        ("canSerializeFMUState", "false", "fmi3SerializeFMUState, fmi3DeserializeFMUState: a saved state as bytes"),
        ("providesDirectionalDerivatives", "false", "fmi3GetDirectionalDerivative: Jacobian × vector"),
        ("providesAdjointDerivatives", "false", "fmi3GetAdjointDerivative: vector × Jacobian"),
        ("providesPerElementDependencies", "false", "fmi3GetVariableDependencies: dependencies per array element"),
    ],
    model_exchange: &[
        ("needsCompletedIntegratorStep", "false", "fmi3CompletedIntegratorStep must follow each integrator step"),
        EVALUATE_DISCRETE_STATES,
    ],
    co_simulation: &[
        VARIABLE_STEP,
        ("fixedInternalStepSize", "", "the step the FMU integrates with inside a communication step"),
        ("maxOutputDerivativeOrder", "0", "the highest order fmi3GetOutputDerivatives gives"),
        ("recommendedIntermediateInputSmoothness", "0", "how often differentiable the intermediate inputs should be"),
        ("providesIntermediateUpdate", "false", "calls the importer's intermediateUpdate back inside fmi3DoStep"),
        ("mightReturnEarlyFromDoStep", "false", "fmi3DoStep may end before the communication point"),
        ("canReturnEarlyAfterIntermediateUpdate", "false", "fmi3DoStep ends early when intermediateUpdate asks"),
        ("hasEventMode", "false", "Co-Simulation with Event Mode (eventModeUsed)"),
        EVALUATE_DISCRETE_STATES,
    ],
    last: &[],
};
const EVALUATE_DISCRETE_STATES: Flag =
    ("providesEvaluateDiscreteStates", "false", "fmi3EvaluateDiscreteStates: the discrete states' next values");

/// The `id` of the variable with 1-based `index` (names may hold any character; indices are safe).
fn variable_anchor(index: usize) -> String {
    format!("variable-{index}")
}

pub fn variables(md: &ModelDescription) -> String {
    let count =
        |causality: &str| md.variables.iter().filter(|v| v.get("causality").unwrap_or("local") == causality).count();
    // FMI 2.0 has scalars only; the column is there when an FMI 3.0 FMU has an array.
    let arrays = md.variables.iter().any(|v| !v.dimensions.is_empty());
    let mut html = format!(
        "<h2 id=\"variables\">Variables</h2>\n<p>Every {} of modelDescription.xml, in its order: {} inputs, {} \
         outputs, {} parameters, {} local or independent, {} in all.{} A unit links to its definition below; an output's direct dependencies \
         (ModelStructure) are the inputs, and for Model Exchange the continuous states, its value changes with \
         at the same instant.</p>\n",
        match md.version {
            Version::Fmi2 => "ScalarVariable",
            Version::Fmi3 => "variable",
        },
        count("input"),
        count("output"),
        count("parameter"),
        md.variables.len() - count("input") - count("output") - count("parameter"),
        md.variables.len(),
        if arrays { " An array's dimensions are its sizes, outermost first; its values are row-major." } else { "" },
    );
    html.push_str("<table id=\"variables-table\">\n<tr>");
    let headers = ["name", "value reference", "causality", "variability", "initial", "type"]
        .into_iter()
        .chain(arrays.then_some("dimensions"))
        .chain(["start", "range", "unit", "display unit", "depends directly on", "description"]);
    for header in headers {
        html.push_str(&format!("<th>{header}</th>"));
    }
    html.push_str("</tr>\n");
    for (i, variable) in md.variables.iter().enumerate() {
        let text = |value: Option<&str>| escape(value.unwrap_or(""));
        let unit = md.unit(variable).map_or(String::new(), |unit| match md.units.iter().position(|u| u.name == unit) {
            Some(u) => format!("<a href=\"#unit-{}\">{}</a>", u + 1, escape(unit)),
            None => escape(unit),
        });
        let cells = [
            format!("<code>{}</code>", escape(variable.name())),
            text(variable.get("valueReference")),
            escape(variable.get("causality").unwrap_or("local")),
            escape(variable.get("variability").unwrap_or(md.version.default_variability(&variable.kind))),
            text(variable.get("initial")),
            escape(&variable.kind),
        ]
        .into_iter()
        .chain(arrays.then(|| dimensions(md, variable)))
        .chain([
            text(md.type_attribute(variable, "start")),
            range(md, variable),
            unit,
            text(md.display_unit(variable)),
            dependencies(md, variable),
            text(variable.get("description")),
        ]);
        html.push_str(&format!("<tr id=\"{}\">", variable_anchor(i + 1)));
        for cell in cells {
            html.push_str(&format!("<td>{cell}</td>"));
        }
        html.push_str("</tr>\n");
    }
    html.push_str("</table>\n");
    html.push_str(&terminals(md));
    html.push_str(&units(md));
    html
}

/// A link to the variable with 1-based `index`, by its name.
fn variable_link(md: &ModelDescription, index: usize) -> String {
    format!("<a href=\"#{}\">{}</a>", variable_anchor(index), escape(md.variables[index - 1].name()))
}

/// An array's sizes, `8 × 6`, a structural parameter's by a link to it; empty for a scalar.
fn dimensions(md: &ModelDescription, variable: &Variable) -> String {
    let sizes = variable.dimensions.iter().map(|dimension| match dimension {
        Dimension::Size(size) => escape(size),
        Dimension::Of(index) => variable_link(md, *index),
    });
    sizes.collect::<Vec<_>>().join(" × ")
}

/// The terminals (FMI 3.0's terminalsAndIcons.xml), each with its members' variables.
fn terminals(md: &ModelDescription) -> String {
    if md.terminals.is_empty() {
        return String::new();
    }
    let mut html = "<h3 id=\"terminals\">Terminals</h3>\n<p>The groups of variables one connection joins \
                    (terminalsAndIcons/terminalsAndIcons.xml): each member by its variable, written \
                    member = variable where the terminal names it otherwise.</p>\n<table id=\"terminals-table\">\n\
                    <tr><th>terminal</th><th>matching rule</th><th>members</th><th>description</th></tr>\n"
        .to_string();
    for terminal in &md.terminals {
        let members = terminal.members.iter().map(|(member, index)| {
            let link = variable_link(md, *index);
            if member == md.variables[index - 1].name() {
                link
            } else {
                format!("{} = {link}", escape(member))
            }
        });
        let get = |key: &str| escape(attribute(&terminal.attributes, key).unwrap_or(""));
        html.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&terminal.name),
            get("matchingRule"),
            members.collect::<Vec<_>>().join(", "),
            get("description"),
        ));
    }
    html.push_str("</table>\n");
    html
}

fn range(md: &ModelDescription, variable: &Variable) -> String {
    match (md.type_attribute(variable, "min"), md.type_attribute(variable, "max")) {
        (Some(min), Some(max)) => format!("{} … {}", escape(min), escape(max)),
        (Some(min), None) => format!("≥ {}", escape(min)),
        (None, Some(max)) => format!("≤ {}", escape(max)),
        (None, None) => String::new(),
    }
}

fn dependencies(md: &ModelDescription, variable: &Variable) -> String {
    match &variable.dependencies {
        None => String::new(),
        Some(None) => "every input (ModelStructure lists none: all are assumed)".to_string(),
        Some(Some(list)) if list.is_empty() => "none".to_string(),
        Some(Some(list)) => list.iter().map(|&i| variable_link(md, i)).collect::<Vec<_>>().join(", "),
    }
}

fn units(md: &ModelDescription) -> String {
    if md.units.is_empty() {
        return String::new();
    }
    let mut html = "<h3 id=\"units\">Units</h3>\n<table id=\"units-table\">\n\
                    <tr><th>unit</th><th>in SI base units</th><th>display units (value = factor × value in the \
                    unit + offset)</th></tr>\n"
        .to_string();
    for (u, unit) in md.units.iter().enumerate() {
        let mut base: Vec<String> = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"]
            .iter()
            .filter_map(|&b| {
                let exponent = attribute(&unit.base, b)?;
                Some(if exponent == "1" { b.to_string() } else { format!("{b}<sup>{}</sup>", escape(exponent)) })
            })
            .collect();
        for (key, label) in [("factor", "× "), ("offset", "+ ")] {
            if let Some(value) = attribute(&unit.base, key) {
                base.push(format!("{label}{}", escape(value)));
            }
        }
        let base = if base.is_empty() { "1".to_string() } else { base.join(" ") };
        let display = unit
            .display
            .iter()
            .map(|d| {
                let get = |key: &str, default: &str| escape(attribute(d, key).unwrap_or(default));
                format!("{}: factor {}, offset {}", get("name", ""), get("factor", "1"), get("offset", "0"))
            })
            .collect::<Vec<_>>()
            .join("; ");
        html.push_str(&format!(
            "<tr id=\"unit-{}\"><td>{}</td><td>{base}</td><td>{display}</td></tr>\n",
            u + 1,
            escape(&unit.name)
        ));
    }
    html.push_str("</table>\n");
    html
}

pub fn capabilities(md: &ModelDescription) -> String {
    let mut html = "<h2 id=\"capabilities\">FMI capabilities</h2>\n".to_string();
    let flags = match md.version {
        Version::Fmi2 => &FMI2,
        Version::Fmi3 => &FMI3,
    };
    let interfaces = [
        ("Model Exchange", "ModelExchange", "model-exchange-table", &md.model_exchange, flags.model_exchange),
        ("Co-Simulation", "CoSimulation", "capabilities-table", &md.co_simulation, flags.co_simulation),
    ];
    for (title, element, id, written, own) in interfaces {
        if let Some(written) = written {
            let all: Vec<&Flag> = flags.first.iter().chain(own).chain(flags.last).collect();
            html.push_str(&interface_table(title, element, id, written, &all, md.version));
        }
    }
    if let Some(experiment) = &md.default_experiment {
        html.push_str(
            "<h3 id=\"default-experiment\">Default experiment</h3>\n<table id=\"default-experiment-table\">\n",
        );
        for (key, value) in experiment {
            html.push_str(&format!("<tr><th>{}</th><td>{}</td></tr>\n", escape(key), escape(value)));
        }
        html.push_str("</table>\n");
    }
    if !md.log_categories.is_empty() {
        html.push_str("<h3 id=\"log-categories\">Log categories</h3>\n<table id=\"log-categories-table\">\n");
        for (name, description) in &md.log_categories {
            html.push_str(&format!(
                "<tr><td><code>{}</code></td><td>{}</td></tr>\n",
                escape(name),
                escape(description)
            ));
        }
        html.push_str("</table>\n");
    }
    html
}

/// Every attribute of one interface element, as written there, then those it leaves out, which
/// take the standard's default; `flags` are the element's in `version`.
fn interface_table(
    title: &str,
    element: &str,
    id: &str,
    written: &[(String, String)],
    flags: &[&Flag],
    version: Version,
) -> String {
    let mut html = format!(
        "<h3>{title}</h3>\n<p>Every attribute of the model description's &lt;{element}&gt;, as written there, then \
         those it leaves out, which take the standard's default.</p>\n<table id=\"{id}\">\n\
         <tr><th>attribute</th><th>value</th><th>what it means ({})</th></tr>\n",
        version.name()
    );
    let meaning = |key: &str| flags.iter().find(|(k, _, _)| *k == key).map_or("", |(_, _, m)| *m);
    for (key, value) in written {
        html.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td></tr>\n",
            escape(key),
            escape(value),
            escape(meaning(key))
        ));
    }
    for (key, default, meaning) in flags.iter().filter(|(k, _, _)| attribute(written, k).is_none()) {
        let value = if default.is_empty() {
            "none (left out)".to_string()
        } else {
            format!("{default} (left out: the default)")
        };
        html.push_str(&format!(
            "<tr class=\"default\"><td><code>{key}</code></td><td>{value}</td><td>{}</td></tr>\n",
            escape(meaning)
        ));
    }
    html.push_str("</table>\n");
    html
}
