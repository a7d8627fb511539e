//! Variables of either type set or read together, every value an f64 (a Boolean 1 or 0): each
//! type goes through its own FMI call, fmi2SetReal/fmi2GetReal or fmi2SetBoolean/fmi2GetBoolean.

use fmi::fmi2::binding::{fmi2Boolean, fmi2False, fmi2True};

use crate::import::{Instance, Kind, Variable};

/// Sets each variable to its value, the Reals in one call and the Booleans (non-zero: true) in
/// another.
pub fn set(instance: &mut Instance, values: &[(&Variable, f64)]) -> Result<(), String> {
    let of = |kind| values.iter().filter(move |(v, _)| v.kind == kind);
    let (references, reals): (Vec<u32>, Vec<f64>) = of(Kind::Real).map(|(v, x)| (v.value_reference, *x)).unzip();
    if !references.is_empty() {
        instance.set_real(&references, &reals)?;
    }
    let (references, booleans): (Vec<u32>, Vec<fmi2Boolean>) =
        of(Kind::Boolean).map(|(v, x)| (v.value_reference, if *x != 0.0 { TRUE } else { FALSE })).unzip();
    if !booleans.is_empty() {
        instance.set_boolean(&references, &booleans)?;
    }
    Ok(())
}

const TRUE: fmi2Boolean = fmi2True as fmi2Boolean;
const FALSE: fmi2Boolean = fmi2False as fmi2Boolean;

/// Variables read together again and again (the outputs at every communication point): split by
/// type once, with a buffer per type, so that a read allocates nothing.
pub struct Readout {
    reals: Group<f64>,
    booleans: Group<fmi2Boolean>,
}

/// The variables of one type: their value references, where each goes among all the values read,
/// and the buffer the FMU writes them to.
struct Group<T> {
    references: Vec<u32>,
    positions: Vec<usize>,
    buffer: Vec<T>,
}

impl<T: Copy + Default> Group<T> {
    fn of(variables: &[&Variable], kind: Kind) -> Self {
        let (positions, references): (Vec<usize>, Vec<u32>) =
            variables.iter().enumerate().filter(|(_, v)| v.kind == kind).map(|(i, v)| (i, v.value_reference)).unzip();
        Self { buffer: vec![T::default(); references.len()], references, positions }
    }
}

impl Readout {
    pub fn new(variables: &[&Variable]) -> Self {
        Self { reals: Group::of(variables, Kind::Real), booleans: Group::of(variables, Kind::Boolean) }
    }

    /// Reads every variable into `values`, in the order given to [`Readout::new`].
    pub fn read(&mut self, instance: &mut Instance, values: &mut [f64]) -> Result<(), String> {
        assert_eq!(values.len(), self.reals.positions.len() + self.booleans.positions.len());
        if !self.reals.references.is_empty() {
            instance.get_real(&self.reals.references, &mut self.reals.buffer)?;
        }
        if !self.booleans.references.is_empty() {
            instance.get_boolean(&self.booleans.references, &mut self.booleans.buffer)?;
        }
        for (&i, &x) in self.reals.positions.iter().zip(&self.reals.buffer) {
            values[i] = x;
        }
        for (&i, &b) in self.booleans.positions.iter().zip(&self.booleans.buffer) {
            values[i] = if b == FALSE { 0.0 } else { 1.0 };
        }
        Ok(())
    }
}
