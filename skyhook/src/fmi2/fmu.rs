//! Skyhook as the FMI layer drives it: inputs and parameters set all or none, outputs and their
//! directional derivatives from the law at the current inputs, and its part of a serialized state.
//! Safe Rust over the generated variable table.

use fmi_layer::state_codec::Reader as StateReader;
use fmi_layer::{fail, CallError, CallResult, Model, Notes, Phase};

use super::mapping::{input_slot, input_value, output_value, parameter_slot, parameter_value};
use crate::model::{BodyRates, Skyhook};
use crate::variables::{Input, Parameter, Variable, GUID, MODEL_IDENTIFIER};

/// The law behind one instance and the body's rates it was last given.
#[derive(Clone, Debug)]
pub struct SkyhookFmu {
    law: Skyhook,
    body: BodyRates,
}

/// The serialized part of an FMU state: the inputs, then the parameters, in modelDescription order.
const STATE_VALUES: usize = Input::COUNT + Parameter::COUNT;

fn resolve(vr: u32) -> CallResult<Variable> {
    fmi_layer::resolve(vr, Variable::from_value_reference)
}

impl Model for SkyhookFmu {
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;
    const GUID: &'static str = GUID;
    const STATE_MAGIC: [u8; 8] = *b"SKYHOOKS";
    const STATE_LENGTH: usize = 8 * STATE_VALUES;

    fn instantiate() -> CallResult<Self> {
        let mut fmu = Self { law: Skyhook::default(), body: BodyRates::default() };
        for input in Input::ALL {
            *input_slot(input, &mut fmu.body) = input.start();
        }
        for parameter in Parameter::ALL {
            *parameter_slot(parameter, &mut fmu.law) = parameter.start();
        }
        fmu.law.validate().map_err(|e| CallError(format!("start values: {e}")))?;
        Ok(fmu)
    }

    fn get_real(&self, _time: f64, references: &[u32], values: &mut [f64]) -> CallResult {
        let forces = self.law.forces(self.body);
        for (&vr, value) in references.iter().zip(values.iter_mut()) {
            *value = match resolve(vr)? {
                Variable::Input(input) => input_value(input, &self.body),
                Variable::Output(output) => output_value(output, &forces),
                Variable::Parameter(parameter) => parameter_value(parameter, &self.law),
            };
        }
        Ok(())
    }

    fn set_real(&mut self, phase: Phase, references: &[u32], values: &[f64]) -> CallResult {
        let (mut law, mut body) = (self.law, self.body);
        for (&vr, &value) in references.iter().zip(values) {
            let variable = resolve(vr)?;
            fmi_layer::check_finite_setting(variable.name(), value, vr)?;
            match variable {
                Variable::Input(input) => *input_slot(input, &mut body) = value,
                Variable::Output(output) => return Err(fmi_layer::output_not_settable(output.name())),
                Variable::Parameter(parameter) => {
                    fmi_layer::check_settable(parameter.name(), parameter.is_tunable(), phase)?;
                    *parameter_slot(parameter, &mut law) = value;
                }
            }
        }
        law.validate().map_err(|e| CallError(e.to_string()))?;
        (self.law, self.body) = (law, body);
        Ok(())
    }

    /// δFa = ∂Fa/∂(ż_v, θ̇_v) · δ, exact, with the inputs as knowns.
    fn get_directional_derivative(
        &self,
        _time: f64,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        result: &mut [f64],
    ) -> CallResult {
        let mut delta = BodyRates::default();
        for (&vr, &change) in knowns.iter().zip(seed) {
            fmi_layer::check_finite_seed(vr, change)?;
            match resolve(vr)? {
                Variable::Input(input) => *input_slot(input, &mut delta) += change,
                other => fail!("{} is not an input: the knowns are the inputs", other.name()),
            }
        }
        let variation = self.law.force_variation(self.body, delta);
        for (&vr, value) in unknowns.iter().zip(result.iter_mut()) {
            let output = match resolve(vr)? {
                Variable::Output(output) => output,
                other => fail!("{} is not an output: the unknowns are the outputs", other.name()),
            };
            *value = output_value(output, &variation);
            if !value.is_finite() {
                fail!("the variation of {} = {value} is not finite: the seed is too large", output.name());
            }
        }
        Ok(())
    }

    /// The law is static: there is nothing to integrate, and the outputs follow the inputs.
    fn step(&mut self, _time: f64, _step_size: f64, _notes: &mut Notes) -> CallResult {
        Ok(())
    }

    fn encode(&self, bytes: &mut Vec<u8>) {
        let inputs = Input::ALL.map(|input| input_value(input, &self.body));
        let parameters = Parameter::ALL.map(|parameter| parameter_value(parameter, &self.law));
        for value in inputs.into_iter().chain(parameters) {
            bytes.extend_from_slice(&value.to_le_bytes());
        }
    }

    fn decode(bytes: &[u8]) -> Result<Self, String> {
        let mut reader = StateReader::new(bytes);
        let mut fmu = Self { law: Skyhook::default(), body: BodyRates::default() };
        for input in Input::ALL {
            *input_slot(input, &mut fmu.body) = reader.finite(input.name())?;
        }
        for parameter in Parameter::ALL {
            *parameter_slot(parameter, &mut fmu.law) = reader.finite(parameter.name())?;
        }
        fmu.law.validate().map_err(|e| format!("stored {e}"))?;
        Ok(fmu)
    }
}

#[cfg(test)]
#[path = "fmu_tests.rs"]
mod tests;
