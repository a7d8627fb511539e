//! RoadProfile as the FMI layer drives it: its parameters select and shape the road, its outputs
//! are the road at the instance's time, through the mapping of its variables (`mapping.rs`). Safe
//! Rust over the generated variable table.

use fmi_layer::state_codec::Reader as StateReader;
use fmi_layer::{fail, CallError, CallResult, Model, Notes, Phase};
use roads::RoadSample;

use super::mapping::{output_profile, output_value, setting, slot, Setting, Slot};
use crate::model::road::{RoadSettings, SelectedRoad};
use crate::variables::{Parameter, Variable, GUID, MODEL_IDENTIFIER};

/// The road behind one instance, and the settings it was built from.
#[derive(Clone, Debug)]
pub struct RoadProfileFmu {
    settings: RoadSettings,
    road: SelectedRoad,
}

/// A value the road cannot hand out: the settings' bounds keep every output finite, so this guards
/// against a road at a time far beyond them.
#[cold]
fn not_finite(vr: u32, value: f64) -> CallError {
    let name = Variable::from_value_reference(vr).map_or("?", Variable::name);
    CallError(format!("{name} = {value}: the road at this time is too large to compute with"))
}

fn resolve(vr: u32) -> CallResult<Variable> {
    fmi_layer::resolve(vr, Variable::from_value_reference)
}

impl RoadProfileFmu {
    /// Applies `set` to each parameter of `references`, then rebuilds the road: all or nothing.
    fn set_parameters<T: Copy>(
        &mut self,
        phase: Phase,
        references: &[u32],
        values: &[T],
        set: impl Fn(Parameter, Slot<'_>, T) -> CallResult,
    ) -> CallResult {
        let mut settings = self.settings;
        for (&vr, &value) in references.iter().zip(values) {
            let parameter = match resolve(vr)? {
                Variable::Parameter(parameter) => parameter,
                Variable::Output(output) => return Err(fmi_layer::output_not_settable(output.name())),
                Variable::Input(input) => match input {},
            };
            fmi_layer::check_settable(parameter.name(), parameter.is_tunable(), phase)?;
            set(parameter, slot(parameter, &mut settings), value)?;
        }
        if settings != self.settings {
            self.road = SelectedRoad::new(&settings).map_err(CallError)?;
            self.settings = settings;
        }
        Ok(())
    }

    fn sample(&self, time: f64) -> RoadSample {
        self.road.at(time)
    }
}

const STATE_VALUES: usize = Parameter::COUNT;

impl Model for RoadProfileFmu {
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;
    const GUID: &'static str = GUID;
    const STATE_MAGIC: [u8; 8] = *b"ROADSTAT";
    /// Every parameter as an f64, in modelDescription order: the road is rebuilt from them.
    const STATE_LENGTH: usize = 8 * STATE_VALUES;

    fn instantiate() -> CallResult<Self> {
        let mut settings = RoadSettings::default();
        for parameter in Parameter::ALL {
            match slot(parameter, &mut settings) {
                Slot::Real(value) => *value = parameter.start(),
                // Integral and within i32: the generator checks the XML's start values.
                Slot::Integer(value) => *value = parameter.start() as i32,
            }
        }
        let road = SelectedRoad::new(&settings).map_err(|e| CallError(format!("start values: {e}")))?;
        Ok(Self { settings, road })
    }

    fn get_real(&self, time: f64, references: &[u32], values: &mut [f64]) -> CallResult {
        let mut sample = None;
        for (&vr, value) in references.iter().zip(values.iter_mut()) {
            *value = match resolve(vr)? {
                Variable::Output(output) => {
                    output_value(output, &output_profile(output, sample.get_or_insert_with(|| self.sample(time)))).0
                }
                Variable::Parameter(parameter) => match setting(parameter, &self.settings) {
                    Setting::Real(real) => real,
                    Setting::Integer(_) => fail!("{} is an Integer: get it with fmi2GetInteger", parameter.name()),
                },
                Variable::Input(input) => match input {},
            };
            if !value.is_finite() {
                return Err(not_finite(vr, *value));
            }
        }
        Ok(())
    }

    fn set_real(&mut self, phase: Phase, references: &[u32], values: &[f64]) -> CallResult {
        self.set_parameters(phase, references, values, |parameter, slot, value| match slot {
            Slot::Real(_) if !value.is_finite() => fail!("{} = {value} is not a finite number", parameter.name()),
            Slot::Real(target) => {
                *target = value;
                Ok(())
            }
            Slot::Integer(_) => fail!("{} is an Integer: set it with fmi2SetInteger", parameter.name()),
        })
    }

    fn get_integer(&self, references: &[u32], values: &mut [i32]) -> CallResult {
        for (&vr, value) in references.iter().zip(values.iter_mut()) {
            *value = match resolve(vr)? {
                Variable::Parameter(parameter) => match setting(parameter, &self.settings) {
                    Setting::Integer(integer) => integer,
                    Setting::Real(_) => fail!("{} is a Real: get it with fmi2GetReal", parameter.name()),
                },
                other => fail!("{} is a Real: get it with fmi2GetReal", other.name()),
            };
        }
        Ok(())
    }

    fn set_integer(&mut self, phase: Phase, references: &[u32], values: &[i32]) -> CallResult {
        self.set_parameters(phase, references, values, |parameter, slot, value| match slot {
            Slot::Integer(target) => {
                let (min, max) = parameter.integer_range().unwrap_or((i32::MIN, i32::MAX));
                if !(min..=max).contains(&value) {
                    fail!("{} = {value} is refused: it must lie in [{min}, {max}]", parameter.name());
                }
                *target = value;
                Ok(())
            }
            Slot::Real(_) => fail!("{} is a Real: set it with fmi2SetReal", parameter.name()),
        })
    }

    /// The exact time derivatives of the outputs: the road's rate and acceleration.
    fn get_output_derivatives(&self, time: f64, references: &[u32], orders: &[i32], values: &mut [f64]) -> CallResult {
        let sample = self.sample(time);
        for ((&vr, &order), value) in references.iter().zip(orders).zip(values.iter_mut()) {
            let output = match resolve(vr)? {
                Variable::Output(output) => output,
                other => fail!("{} is not an output: only outputs have derivatives to get", other.name()),
            };
            fmi_layer::first_output_derivative(order, output.name())?;
            *value = output_value(output, &output_profile(output, &sample)).1;
            if !value.is_finite() {
                return Err(not_finite(vr, *value));
            }
        }
        Ok(())
    }

    /// The road is a function of time alone: there is nothing to integrate.
    fn step(&mut self, _time: f64, _step_size: f64, _notes: &mut Notes) -> CallResult {
        Ok(())
    }

    fn encode(&self, bytes: &mut Vec<u8>) {
        for parameter in Parameter::ALL {
            bytes.extend_from_slice(&setting(parameter, &self.settings).as_f64().to_le_bytes());
        }
    }

    fn decode(bytes: &[u8]) -> Result<Self, String> {
        let mut reader = StateReader::new(bytes);
        // Every setting is read back, so the start values do not matter.
        let mut settings = RoadSettings::default();
        for parameter in Parameter::ALL {
            let value = reader.finite(parameter.name())?;
            match slot(parameter, &mut settings) {
                Slot::Real(target) => *target = value,
                Slot::Integer(target) => {
                    let (min, max) = parameter.integer_range().unwrap_or((i32::MIN, i32::MAX));
                    if value.fract() != 0.0 || value < f64::from(min) || value > f64::from(max) {
                        return Err(format!(
                            "the stored {} = {value} is not an Integer in [{min}, {max}]",
                            parameter.name()
                        ));
                    }
                    *target = value as i32;
                }
            }
        }
        let road = SelectedRoad::new(&settings).map_err(|e| format!("stored {e}"))?;
        Ok(Self { settings, road })
    }
}

#[cfg(test)]
#[path = "fmu_tests.rs"]
mod tests;
