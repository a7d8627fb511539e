//! The FMU's variables come from `modelDescription/modelDescription.xml`: the shared generator checks
//! it and writes the Rust side of it (see `crates/model-description`). The FMI 3.0 description in
//! `modelDescription/fmi3/` is checked against it, and the FMI 3.0 FMU's files written beside.

fn main() {
    model_description::generate("HalfVehicleRoll");
    model_description::generate_fmi3("HalfVehicleRoll");
}
