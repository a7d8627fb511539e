//! TypeDefinitions: Float64Types that carry their variables' unit, display unit and nominal.
//!
//! They exist for the Rust `fmi` crate (fmi-schema 0.8), which refuses `unit`, `displayUnit` and
//! `nominal` on a `<Float64>` though FMI 3.0 allows them there, and reads them on a
//! `<Float64Type>`. So here a Float64 takes them from its declaredType and may not write them
//! itself. A variable's effective values are its type's, overridden by its own (in FMI 3.0 as in
//! FMI 2.0 a type's attributes are defaults that the variable may override): the FMI 2.0
//! variable's are resolved the same way through its SimpleType, and the two are compared.

use std::collections::{BTreeMap, BTreeSet};

use super::Element;
use crate::{units, ModelDescription};

/// What a type gives its variables: all a Float64Type here carries but its name and description.
pub(crate) const UNIT_ATTRIBUTES: [&str; 3] = ["unit", "displayUnit", "nominal"];

/// The types of TypeDefinitions, checked.
#[derive(Debug)]
pub(crate) struct Types<'a> {
    /// Every element of TypeDefinitions (not only the Float64Types, so that a declaredType naming
    /// another kind is told so), the first of each name.
    by_name: BTreeMap<&'a str, &'a Element>,
}

/// Checks TypeDefinitions: Float64Types alone, names unique, only the unit attributes, each unit
/// and display unit defined in `units`, nominals finite and positive.
pub(crate) fn check<'a>(fmi3: &'a Element, units: &ModelDescription, errors: &mut Vec<String>) -> Types<'a> {
    let mut by_name = BTreeMap::new();
    for ty in fmi3.grandchildren("TypeDefinitions") {
        let Some(name) = ty.attribute("name") else {
            errors.push(format!("a <{}> in TypeDefinitions has no name", ty.name));
            continue;
        };
        let what = format!("{} {name}", ty.name);
        if by_name.contains_key(name) {
            errors.push(format!("{what}: the name is another type's too in TypeDefinitions"));
            continue;
        }
        by_name.insert(name, ty);
        if ty.name != "Float64Type" {
            errors.push(format!(
                "{what}: only Float64Types are supported: types are here to carry the Float64 variables' units"
            ));
            continue;
        }
        let extra = ty.attributes.keys().filter(|k| !matches!(k.as_str(), "name" | "description"));
        for key in extra.filter(|k| !UNIT_ATTRIBUTES.contains(&k.as_str())) {
            errors.push(format!(
                "{what}: {key} is not supported: a type carries only unit, displayUnit and nominal, which the checks \
                 compare with the FMI 2.0 file"
            ));
        }
        errors.extend(units::unit_and_display_unit(units, ty.attribute("unit"), ty.attribute("displayUnit"), &what));
        match units::optional_number(&ty.attributes, "nominal", &what) {
            Ok(nominal) => errors.extend(nominal.and_then(|x| units::positive(x, &format!("{what}: nominal")))),
            Err(e) => errors.push(e),
        }
        if let Some(child) = ty.children.first() {
            errors.push(format!("{what}: <{}> inside is not supported", child.name));
        }
    }
    Types { by_name }
}

impl<'a> Types<'a> {
    /// The Float64Type that `element`, the variable `name`, declares, if it declares one.
    pub(crate) fn of(&self, element: &Element, name: &str) -> Result<Option<&'a Element>, String> {
        let Some(declared) = element.attribute("declaredType") else { return Ok(None) };
        if element.name != "Float64" {
            return Err(format!(
                "{name}: declaredType on a <{}>: only a Float64 takes a type here (for its unit attributes)",
                element.name
            ));
        }
        match self.by_name.get(declared) {
            None => Err(format!("{name}: declaredType {declared} is not in TypeDefinitions")),
            Some(ty) if ty.name != "Float64Type" => {
                Err(format!("{name}: declaredType {declared} is a <{}>, a Float64's type is a <Float64Type>", ty.name))
            }
            Some(ty) => Ok(Some(ty)),
        }
    }

    /// One message per Float64Type that none of `declared` (the variables' declaredTypes) names: a
    /// type nobody uses says nothing, or a variable lost its declaredType.
    pub(crate) fn unused<'b>(&self, declared: impl Iterator<Item = &'b str>) -> Vec<String> {
        let declared: BTreeSet<&str> = declared.collect();
        self.by_name
            .iter()
            .filter(|(name, ty)| ty.name == "Float64Type" && !declared.contains(*name))
            .map(|(name, _)| format!("Float64Type {name} is the declaredType of no variable: remove it"))
            .collect()
    }
}

/// The unit attributes written on the Float64 `element` (the variable `name`) itself, each refused
/// with the reason.
pub(crate) fn written_on_variable<'e>(element: &'e Element, name: &'e str) -> impl Iterator<Item = String> + 'e {
    let float = element.name == "Float64";
    UNIT_ATTRIBUTES.into_iter().filter(move |key| float && element.attributes.contains_key(*key)).map(move |key| {
        format!(
            "{name}: {key} on the variable itself: the fmi crate (fmi-schema 0.8) refuses to load it on a <Float64>, \
             though FMI 3.0 allows it; give it through a declaredType (a Float64Type in TypeDefinitions)"
        )
    })
}

/// A variable's `attributes` as they hold for it, given the type it declares: the unit attributes
/// its own or else the type's, and no declaredType (what it stands for is resolved).
pub(crate) fn resolved(attributes: &BTreeMap<String, String>, ty: Option<&Element>) -> BTreeMap<String, String> {
    let mut resolved = attributes.clone();
    resolved.remove("declaredType");
    for key in UNIT_ATTRIBUTES {
        if let Some(value) = ty.and_then(|ty| ty.attribute(key)) {
            resolved.entry(key.into()).or_insert_with(|| value.into());
        }
    }
    resolved
}

/// The FMI 2.0 type of `typed` (a ScalarVariable's `<Real>`, …): the element of its kind inside the
/// SimpleType it declares, if any (the FMI 2.0 checks refuse a declaredType that names none).
pub(crate) fn fmi2_type<'a>(fmi2: &'a Element, typed: &Element) -> Option<&'a Element> {
    let declared = typed.attribute("declaredType")?;
    let simple_type = fmi2.grandchildren("TypeDefinitions").find(|t| t.attribute("name") == Some(declared))?;
    simple_type.child(&typed.name)
}

#[cfg(test)]
mod tests {
    use crate::fmi3::tests::{refused, sources};

    const TYPE: &str = r#"<Float64Type name="Length_mm" unit="m" displayUnit="mm"/>"#;

    #[test]
    fn a_type_is_a_float64_type_with_defined_units() {
        refused(
            sources().fmi3(TYPE, r#"<Float64Type name="Length_mm" unit="km" displayUnit="mm"/>"#),
            "Float64Type Length_mm: unit km is not in UnitDefinitions",
        );
        refused(
            sources().fmi3(TYPE, r#"<Float64Type name="Length_mm" unit="m" displayUnit="deg"/>"#),
            "Float64Type Length_mm: displayUnit deg is not a DisplayUnit of unit m",
        );
        refused(
            sources().fmi3(TYPE, r#"<Float64Type name="Length_mm" displayUnit="mm"/>"#),
            "Float64Type Length_mm: displayUnit mm without a unit",
        );
        refused(
            sources().fmi3(TYPE, &format!(r#"{TYPE}<Int32Type name="Count"/>"#)),
            "Int32Type Count: only Float64Types are supported",
        );
        refused(
            sources().fmi3(TYPE, r#"<Float64Type name="Length_mm" unit="m" displayUnit="mm" quantity="Length"/>"#),
            "Float64Type Length_mm: quantity is not supported: a type carries only unit, displayUnit and nominal",
        );
        refused(
            sources().fmi3(TYPE, r#"<Float64Type unit="m" displayUnit="mm"/>"#),
            "a <Float64Type> in TypeDefinitions has no name",
        );
        refused(
            sources()
                .fmi3(TYPE, r#"<Float64Type name="Length_mm" unit="m" displayUnit="mm"><Annotations/></Float64Type>"#),
            "Float64Type Length_mm: <Annotations> inside is not supported",
        );
    }

    #[test]
    fn a_types_nominal_is_finite_and_positive() {
        for nominal in ["0", "-0.1", "inf", "NaN"] {
            let ty = format!(r#"<Float64Type name="Length_mm" unit="m" displayUnit="mm" nominal="{nominal}"/>"#);
            refused(sources().fmi3(TYPE, &ty), "Float64Type Length_mm: nominal");
        }
        refused(
            sources().fmi3(TYPE, r#"<Float64Type name="Length_mm" unit="m" displayUnit="mm" nominal="small"/>"#),
            r#"Float64Type Length_mm: nominal "small" is not a number"#,
        );
    }

    #[test]
    fn type_names_are_unique_and_every_type_is_used() {
        refused(
            sources().fmi3(TYPE, &format!(r#"{TYPE}<Float64Type name="Length_mm" unit="m"/>"#)),
            "Float64Type Length_mm: the name is another type's too in TypeDefinitions",
        );
        refused(
            sources().fmi3(TYPE, &format!(r#"{TYPE}<Float64Type name="Width" unit="m"/>"#)),
            "Float64Type Width is the declaredType of no variable: remove it",
        );
    }

    #[test]
    fn a_declared_type_is_a_float64_type_of_type_definitions() {
        refused(
            sources().fmi3(r#"declaredType="Length_mm""#, r#"declaredType="Width""#),
            "y: declaredType Width is not in TypeDefinitions",
        );
        refused(
            sources()
                .fmi3(TYPE, &format!(r#"{TYPE}<Int32Type name="Count"/>"#))
                .fmi3(r#"declaredType="Length_mm""#, r#"declaredType="Count""#),
            "y: declaredType Count is a <Int32Type>, a Float64's type is a <Float64Type>",
        );
        refused(
            sources().fmi3(r#"description="switch""#, r#"description="switch" declaredType="Length""#),
            "on: declaredType on a <Boolean>: only a Float64 takes a type here",
        );
    }

    #[test]
    fn the_unit_attributes_are_resolved_through_the_type_and_compared() {
        // The type's unit, display unit and nominal are the variable's: a type that differs from
        // the FMI 2.0 variable is refused for each difference, naming the type.
        let mm_nominal = r#"<Float64Type name="Length_mm" unit="m" displayUnit="mm" nominal="0.5"/>"#;
        refused(
            sources().fmi3(TYPE, mm_nominal),
            r#"y (declaredType Length_mm): nominal is "0.5"; by the FMI 2.0 file it is absent"#,
        );
        let cm = r#"<Float64Type name="Length_mm" unit="m" displayUnit="cm"/>"#;
        refused(
            sources().fmi3(TYPE, cm),
            r#"y (declaredType Length_mm): displayUnit is "cm"; by the FMI 2.0 file it is "mm""#,
        );
        // Another type of the same values passes: only what they resolve to counts.
        let length = r#"<Float64Type name="Length" unit="m"/>"#;
        let other = sources()
            .fmi3(length, &format!(r#"{length}<Float64Type name="Length_again" unit="m"/>"#))
            .fmi3(r#"description="real" declaredType="Length""#, r#"description="real" declaredType="Length_again""#);
        assert!(other.check().is_ok(), "{:?}", other.check());
        // An FMI 2.0 SimpleType resolves the same way, the variable's own attribute overriding
        // the type's: declaredType names differ, the values agree.
        let fmi2_typed = |real: &str| {
            sources().fmi2(r#"<Real unit="m" displayUnit="mm"/>"#, real).fmi2(
                "<LogCategories>",
                r#"<TypeDefinitions><SimpleType name="Travel"><Real unit="m"/></SimpleType></TypeDefinitions><LogCategories>"#,
            )
        };
        let own_display_unit = fmi2_typed(r#"<Real declaredType="Travel" displayUnit="mm"/>"#);
        assert!(own_display_unit.check().is_ok(), "{:?}", own_display_unit.check());
        refused(
            fmi2_typed(r#"<Real declaredType="Travel"/>"#),
            r#"y (declaredType Length_mm): displayUnit is "mm"; by the FMI 2.0 file it is absent"#,
        );
    }

    #[test]
    fn the_unit_attributes_are_refused_on_a_float64_variable() {
        for (from, to, attribute) in [
            (r#"description="real" declaredType="Length""#, r#"description="real" unit="m""#, "p: unit"),
            (
                r#"description="out" declaredType="Length_mm""#,
                r#"description="out" declaredType="Length" displayUnit="mm""#,
                "y: displayUnit",
            ),
            (
                r#"description="gains" declaredType="Ratio""#,
                r#"description="gains" declaredType="Ratio" nominal="1""#,
                "K: nominal",
            ),
        ] {
            let expected = format!(
                "{attribute} on the variable itself: the fmi crate (fmi-schema 0.8) refuses to load it on a <Float64>"
            );
            refused(sources().fmi3(from, to), &expected);
            refused(sources().fmi3(from, to), "give it through a declaredType");
        }
    }
}
