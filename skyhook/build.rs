//! The FMU's variables come from `modelDescription/modelDescription.xml`: the shared generator checks
//! it and writes the Rust side of it (see `crates/model-description`).

fn main() {
    model_description::generate("Skyhook");
}
