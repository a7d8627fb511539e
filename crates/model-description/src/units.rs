//! Units: `UnitDefinitions` (each unit's SI base-unit exponents and its display units), the Real
//! `SimpleType`s of `TypeDefinitions` a variable may take its unit from, and the checks that every
//! unit and display unit a variable uses is defined, with finite, positive factors and nominals.
//!
//! FMI 2.0 (section 2.2.2): a variable's value is in its `unit`; a display unit shows it as
//! `factor * value + offset`; the base unit is `factor * value + offset` in SI base units raised
//! to the given exponents. `nominal` must be > 0.

use std::collections::{BTreeMap, BTreeSet};

use crate::{Kind, ModelDescription, Variable};

/// The exponents `BaseUnit` may carry: the SI base units and the radian.
const EXPONENTS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

#[derive(Debug)]
pub(crate) struct Unit {
    pub(crate) name: String,
    /// `factor` and `offset` of the `BaseUnit`, if the unit has one.
    pub(crate) base: Option<(f64, f64)>,
    pub(crate) display_units: Vec<DisplayUnit>,
}

#[derive(Debug)]
pub(crate) struct DisplayUnit {
    pub(crate) name: String,
    pub(crate) factor: f64,
    pub(crate) offset: f64,
}

/// A `TypeDefinitions/SimpleType`: the defaults its variables inherit.
#[derive(Debug)]
pub(crate) struct SimpleType {
    pub(crate) name: String,
    /// `Real`, `Integer`, …: the element inside the SimpleType, once read.
    pub(crate) kind: Option<String>,
    pub(crate) unit: Option<String>,
    pub(crate) display_unit: Option<String>,
    pub(crate) nominal: Option<f64>,
}

/// A variable's unit, display unit and nominal as they hold for it: its own, or else its declared
/// type's.
pub(crate) struct Effective<'a> {
    pub(crate) unit: Option<&'a str>,
    pub(crate) display_unit: Option<&'a str>,
    pub(crate) nominal: Option<f64>,
}

type Attributes = BTreeMap<String, String>;

/// `key` as a number, if given.
pub(crate) fn optional_number(attrs: &Attributes, key: &str, what: &str) -> Result<Option<f64>, String> {
    attrs.get(key).map(|s| s.parse().map_err(|e| format!("{what}: {key} {s:?} is not a number: {e}"))).transpose()
}

/// `key` as a number, `default` when absent.
fn number(attrs: &Attributes, key: &str, default: f64, what: &str) -> Result<f64, String> {
    Ok(optional_number(attrs, key, what)?.unwrap_or(default))
}

pub(crate) fn unit(attrs: &Attributes) -> Result<Unit, String> {
    let name = attrs.get("name").ok_or("a Unit has no name")?.clone();
    Ok(Unit { name, base: None, display_units: Vec::new() })
}

/// A `BaseUnit`: integral exponents of the SI base units (and rad), a factor and an offset.
pub(crate) fn base_unit(unit: &mut Unit, attrs: &Attributes) -> Result<(), String> {
    let what = format!("BaseUnit of unit {}", unit.name);
    if unit.base.is_some() || !unit.display_units.is_empty() {
        return Err(format!("{what}: one BaseUnit, before the DisplayUnits"));
    }
    for (key, value) in attrs {
        if EXPONENTS.contains(&key.as_str()) {
            value.parse::<i32>().map_err(|e| format!("{what}: exponent {key}={value:?} is not an integer: {e}"))?;
        } else if key != "factor" && key != "offset" {
            return Err(format!("{what}: unknown attribute {key} (exponents are {})", EXPONENTS.join(", ")));
        }
    }
    unit.base = Some((number(attrs, "factor", 1.0, &what)?, number(attrs, "offset", 0.0, &what)?));
    Ok(())
}

pub(crate) fn display_unit(unit: &mut Unit, attrs: &Attributes) -> Result<(), String> {
    let what = format!("a DisplayUnit of unit {}", unit.name);
    let name = attrs.get("name").ok_or_else(|| format!("{what} has no name"))?.clone();
    let what = format!("DisplayUnit {name} of unit {}", unit.name);
    let (factor, offset) = (number(attrs, "factor", 1.0, &what)?, number(attrs, "offset", 0.0, &what)?);
    unit.display_units.push(DisplayUnit { name, factor, offset });
    Ok(())
}

pub(crate) fn simple_type(attrs: &Attributes) -> Result<SimpleType, String> {
    let name = attrs.get("name").ok_or("a SimpleType has no name")?.clone();
    Ok(SimpleType { name, kind: None, unit: None, display_unit: None, nominal: None })
}

/// The element inside a `SimpleType`: its kind and, for a Real, its unit attributes.
pub(crate) fn simple_type_content(ty: &mut SimpleType, kind: &str, attrs: &Attributes) -> Result<(), String> {
    if ty.kind.replace(kind.to_owned()).is_some() {
        return Err(format!("SimpleType {} has more than one type element", ty.name));
    }
    ty.unit = attrs.get("unit").cloned();
    ty.display_unit = attrs.get("displayUnit").cloned();
    ty.nominal = optional_number(attrs, "nominal", &format!("SimpleType {}", ty.name))?;
    Ok(())
}

impl ModelDescription {
    fn simple_type(&self, name: &str) -> Option<&SimpleType> {
        self.types.iter().find(|t| t.name == name)
    }

    /// The variable's unit, display unit and nominal: its own, or else its declared type's.
    pub(crate) fn effective<'a>(&'a self, v: &'a Variable) -> Effective<'a> {
        let ty = v.declared_type.as_deref().and_then(|t| self.simple_type(t));
        Effective {
            unit: v.unit.as_deref().or_else(|| ty.and_then(|t| t.unit.as_deref())),
            display_unit: v.display_unit.as_deref().or_else(|| ty.and_then(|t| t.display_unit.as_deref())),
            nominal: v.nominal.or_else(|| ty.and_then(|t| t.nominal)),
        }
    }
}

/// Every rule on units, display units, types and nominals; all violations at once.
pub(crate) fn check(md: &ModelDescription) -> Vec<String> {
    let mut errors = Vec::new();
    let mut names = BTreeSet::new();
    for unit in &md.units {
        let u = &unit.name;
        if !names.insert(u.as_str()) {
            errors.push(format!("unit {u} is defined twice in UnitDefinitions"));
        }
        if let Some((factor, offset)) = unit.base {
            errors.extend(positive(factor, &format!("unit {u}: BaseUnit factor")));
            errors.extend(finite(offset, &format!("unit {u}: BaseUnit offset")));
        }
        let mut display_names = BTreeSet::new();
        for display in &unit.display_units {
            let what = format!("unit {u}: DisplayUnit {}", display.name);
            if !display_names.insert(display.name.as_str()) {
                errors.push(format!("{what} is defined twice"));
            }
            errors.extend(positive(display.factor, &format!("{what} factor")));
            errors.extend(finite(display.offset, &format!("{what} offset")));
        }
    }
    let mut type_names = BTreeSet::new();
    for ty in &md.types {
        let what = format!("SimpleType {}", ty.name);
        if !type_names.insert(ty.name.as_str()) {
            errors.push(format!("{what} is defined twice"));
        }
        if ty.kind.is_none() {
            errors.push(format!("{what} has no type element (Real, Integer, …)"));
        }
        // A variable inherits these, and only a Real may carry them.
        if ty.kind.as_deref().is_some_and(|kind| kind != "Real") {
            let given = given_unit_attributes(&ty.unit, &ty.display_unit, ty.nominal);
            errors.extend(given.map(|attribute| format!("{what}: only a Real type has a {attribute}")));
        }
        errors.extend(unit_and_display_unit(md, ty.unit.as_deref(), ty.display_unit.as_deref(), &what));
        errors.extend(ty.nominal.and_then(|x| positive(x, &format!("{what}: nominal"))));
    }
    for v in &md.variables {
        errors.extend(check_variable(md, v));
    }
    errors
}

fn check_variable(md: &ModelDescription, v: &Variable) -> Vec<String> {
    let n = &v.name;
    let mut errors = Vec::new();
    if let Some(t) = &v.declared_type {
        let kind = format!("{:?}", v.kind);
        match md.simple_type(t) {
            None => errors.push(format!("{n}: declaredType {t} is not in TypeDefinitions")),
            Some(ty) if ty.kind.as_deref() != Some(kind.as_str()) => errors.push(format!(
                "{n}: declaredType {t} is of kind {}, the variable of kind {kind}",
                ty.kind.as_deref().unwrap_or("none")
            )),
            Some(_) => {}
        }
    }
    match v.kind {
        Kind::Real => {
            let effective = md.effective(v);
            match effective.unit {
                None => errors.push(format!("{n}: a Real needs a unit")),
                Some(_) => errors.extend(unit_and_display_unit(md, effective.unit, effective.display_unit, n)),
            }
            errors.extend(v.nominal.and_then(|x| positive(x, &format!("{n}: nominal"))));
        }
        Kind::Integer | Kind::Boolean => {
            let kind = if v.kind == Kind::Integer { "an Integer" } else { "a Boolean" };
            let given = given_unit_attributes(&v.unit, &v.display_unit, v.nominal);
            errors.extend(given.map(|attribute| format!("{n}: {kind} has no {attribute} in FMI 2.0")));
        }
    }
    errors
}

/// Which of the attributes only a Real may have (`unit`, `displayUnit`, `nominal`) are given.
fn given_unit_attributes(
    unit: &Option<String>,
    display_unit: &Option<String>,
    nominal: Option<f64>,
) -> impl Iterator<Item = &'static str> {
    [(unit.is_some(), "unit"), (display_unit.is_some(), "displayUnit"), (nominal.is_some(), "nominal")]
        .into_iter()
        .filter_map(|(given, attribute)| given.then_some(attribute))
}

/// `unit`, if given, is in UnitDefinitions, and `display_unit`, if given, is one of its display units.
pub(crate) fn unit_and_display_unit(
    md: &ModelDescription,
    unit: Option<&str>,
    display_unit: Option<&str>,
    what: &str,
) -> Vec<String> {
    let defined = unit.map(|u| (u, md.units.iter().find(|d| d.name == u)));
    match (defined, display_unit) {
        (Some((u, None)), _) => vec![format!("{what}: unit {u} is not in UnitDefinitions")],
        (Some((u, Some(unit))), Some(display)) if !unit.display_units.iter().any(|d| d.name == display) => {
            vec![format!("{what}: displayUnit {display} is not a DisplayUnit of unit {u}")]
        }
        (None, Some(display)) => vec![format!("{what}: displayUnit {display} without a unit")],
        _ => Vec::new(),
    }
}

pub(crate) fn positive(x: f64, what: &str) -> Option<String> {
    (!(x.is_finite() && x > 0.0)).then(|| format!("{what} {x} must be finite and positive"))
}

fn finite(x: f64, what: &str) -> Option<String> {
    (!x.is_finite()).then(|| format!("{what} {x} must be finite"))
}

#[cfg(test)]
mod tests {
    use crate::tests::{errors, refused, source};
    use crate::{parse, rust_source};

    /// The test description's units with display units, a Real and an Integer type: `m` shows in
    /// mm, `rad` in deg.
    fn with_units(s: String) -> String {
        s.replace(
            r#"<UnitDefinitions><Unit name="m"/></UnitDefinitions>"#,
            r#"<UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/><DisplayUnit name="mm" factor="1000"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Travel"><Real unit="m" displayUnit="mm" nominal="0.1"/></SimpleType>
    <SimpleType name="Count"><Integer/></SimpleType>
  </TypeDefinitions>"#,
        )
    }

    /// `edit` applied to the description with units.
    fn refused_with_units(edit: impl Fn(String) -> String, expected: &str) {
        refused(|s| edit(with_units(s)), expected);
    }

    const OUTPUT: &str = r#"<Real unit="m"/>"#;

    #[test]
    fn display_units_nominals_and_declared_types_pass() {
        let output = r#"<Real unit="m" displayUnit="mm" nominal="0.05"/>"#;
        assert_eq!(errors(|s| with_units(s).replace(OUTPUT, output)), Vec::<String>::new());
        // The output takes its unit from its type: the generated table has it.
        let typed = |s: String| with_units(s).replace(OUTPUT, r#"<Real declaredType="Travel"/>"#);
        assert_eq!(errors(typed), Vec::<String>::new());
        let code = rust_source(&parse(&source(typed)).unwrap(), "{guid}", "M");
        assert!(code.contains("/// out [m]"), "{code}");
    }

    #[test]
    fn a_unit_a_variable_uses_must_be_defined() {
        refused_with_units(|s| s.replace(OUTPUT, r#"<Real unit="km"/>"#), "y: unit km is not in UnitDefinitions");
        refused_with_units(|s| s.replace(OUTPUT, "<Real/>"), "y: a Real needs a unit");
        refused_with_units(
            |s| s.replace(r#"<Real unit="m" displayUnit="mm" nominal="0.1"/>"#, r#"<Real unit="mm"/>"#),
            "SimpleType Travel: unit mm is not in UnitDefinitions",
        );
        refused_with_units(
            |s| s.replace(OUTPUT, r#"<Real declaredType="Width"/>"#),
            "y: declaredType Width is not in TypeDefinitions",
        );
        refused_with_units(
            |s| s.replace(OUTPUT, r#"<Real declaredType="Count"/>"#),
            "declaredType Count is of kind Integer, the variable of kind Real",
        );
    }

    #[test]
    fn a_display_unit_must_belong_to_the_variables_unit() {
        let deg = r#"<Real unit="m" displayUnit="deg"/>"#;
        refused_with_units(|s| s.replace(OUTPUT, deg), "y: displayUnit deg is not a DisplayUnit of unit m");
        refused_with_units(|s| s.replace(OUTPUT, r#"<Real unit="m" displayUnit="km"/>"#), "displayUnit km");
        // A unit of the variable's own overrides its type's, and the type's display unit is not one
        // of the new unit's.
        refused_with_units(
            |s| s.replace(OUTPUT, r#"<Real declaredType="Travel" unit="rad"/>"#),
            "y: displayUnit mm is not a DisplayUnit of unit rad",
        );
        refused_with_units(
            |s| s.replace(r#"displayUnit="mm" nominal="0.1""#, r#"displayUnit="deg""#),
            "SimpleType Travel: displayUnit deg is not a DisplayUnit of unit m",
        );
    }

    #[test]
    fn factors_must_be_finite_and_positive() {
        for factor in ["0", "-1000", "INF", "NaN"] {
            refused_with_units(
                |s| s.replace(r#"factor="1000""#, &format!(r#"factor="{factor}""#)),
                "unit m: DisplayUnit mm factor",
            );
            refused_with_units(
                |s| s.replace(r#"<BaseUnit m="1"/>"#, &format!(r#"<BaseUnit m="1" factor="{factor}"/>"#)),
                "unit m: BaseUnit factor",
            );
        }
        refused_with_units(|s| s.replace(r#"factor="1000""#, r#"factor="1e3mm""#), "factor \"1e3mm\" is not a number");
        refused_with_units(
            |s| s.replace(r#"factor="1000""#, r#"factor="1000" offset="-inf""#),
            "DisplayUnit mm offset -inf must be finite",
        );
        refused_with_units(|s| s.replace(r#"<BaseUnit m="1"/>"#, r#"<BaseUnit m="0.5"/>"#), "exponent m=\"0.5\"");
        refused_with_units(
            |s| s.replace(r#"<BaseUnit m="1"/>"#, r#"<BaseUnit metre="1"/>"#),
            "unknown attribute metre",
        );
    }

    #[test]
    fn nominals_must_be_finite_and_positive() {
        for nominal in ["0", "-0.1", "inf", "NaN"] {
            let output = format!(r#"<Real unit="m" nominal="{nominal}"/>"#);
            refused_with_units(|s| s.replace(OUTPUT, &output), "y: nominal");
            let typed = format!(r#"nominal="{nominal}""#);
            refused_with_units(|s| s.replace(r#"nominal="0.1""#, &typed), "SimpleType Travel: nominal");
        }
        refused_with_units(|s| s.replace(OUTPUT, r#"<Real unit="m" nominal="small"/>"#), "y: nominal \"small\"");
    }

    #[test]
    fn names_are_unique() {
        let twice = r#"<Unit name="rad"><BaseUnit rad="2"/></Unit></UnitDefinitions>"#;
        refused_with_units(|s| s.replace("</UnitDefinitions>", twice), "unit rad is defined twice in UnitDefinitions");
        let mm_twice = r#"<DisplayUnit name="mm" factor="1000"/><DisplayUnit name="mm" factor="1e-3"/>"#;
        refused_with_units(
            |s| s.replace(r#"<DisplayUnit name="mm" factor="1000"/>"#, mm_twice),
            "unit m: DisplayUnit mm is defined twice",
        );
        // Display units of different units may share a name (FMI 2.0, fmi2Unit.xsd).
        let shared = r#"<DisplayUnit name="deg" factor="57.29577951308232"/><DisplayUnit name="milli" factor="1000"/>"#;
        let milli = |s: String| {
            with_units(s)
                .replace(r#"<DisplayUnit name="mm" factor="1000"/>"#, r#"<DisplayUnit name="milli" factor="1000"/>"#)
                .replace(r#"<DisplayUnit name="deg" factor="57.29577951308232"/>"#, shared)
                .replace(r#"displayUnit="mm""#, r#"displayUnit="milli""#)
        };
        assert_eq!(errors(milli), Vec::<String>::new());
        let type_twice = r#"<SimpleType name="Count"><Integer/></SimpleType></TypeDefinitions>"#;
        refused_with_units(|s| s.replace("</TypeDefinitions>", type_twice), "SimpleType Count is defined twice");
    }

    #[test]
    fn an_integer_has_no_unit_display_unit_or_nominal() {
        let integer = r#"<Integer start="2" min="1" max="4"/>"#;
        for (attribute, value) in [("unit", "m"), ("displayUnit", "mm"), ("nominal", "2")] {
            let with = format!(r#"<Integer start="2" min="1" max="4" {attribute}="{value}"/>"#);
            refused_with_units(|s| s.replace(integer, &with), &format!("n: an Integer has no {attribute} in FMI 2.0"));
        }
        refused_with_units(
            |s| s.replace(integer, r#"<Integer declaredType="Travel" start="2" min="1" max="4"/>"#),
            "n: declaredType Travel is of kind Real, the variable of kind Integer",
        );
    }
}
