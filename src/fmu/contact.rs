//! The vehicle's Booleans (its wheels' contact, `tyre_lift_off`) and what it reports of its mode
//! switches: each event under `logEvents`, a linear tyre's negative load as a warning.

use fmi_layer::{fail, CallResult, Notes, Phase};

use super::mapping::{output_source, parameter_value, set_parameter, OutputSource};
use super::{resolve, HalfVehicleFmu};
use crate::model::{Change, InputVector, Signal};
use crate::variables::{Output, Variable};

impl HalfVehicleFmu {
    /// `fmi2GetBoolean`: the contact outputs and the Boolean parameter.
    pub(super) fn read_booleans(&self, references: &[u32], values: &mut [i32]) -> CallResult {
        for (&vr, value) in references.iter().zip(values.iter_mut()) {
            let variable = resolve(vr)?;
            let truth = match variable {
                Variable::Output(output) => match output_source(output) {
                    OutputSource::Contact(side) => self.vehicle.in_contact(side, &self.inputs),
                    _ => fail!("{} is a Real: it is read with fmi2GetReal (fmi3GetFloat64)", variable.name()),
                },
                Variable::Parameter(parameter) if parameter.is_boolean() => {
                    parameter_value(parameter, self.vehicle.parameters(), &self.initial_state) != 0.0
                }
                _ => fail!("{} is a Real: it is read with fmi2GetReal (fmi3GetFloat64)", variable.name()),
            };
            *value = i32::from(truth);
        }
        Ok(())
    }

    /// `fmi2SetBoolean`: the Boolean parameter, all or none.
    pub(super) fn write_booleans(&mut self, phase: Phase, references: &[u32], values: &[i32]) -> CallResult {
        let (mut parameters, mut initial_state) = (*self.vehicle.parameters(), self.initial_state);
        for (&vr, &value) in references.iter().zip(values) {
            match resolve(vr)? {
                Variable::Parameter(parameter) if parameter.is_boolean() => {
                    fmi_layer::check_settable(parameter.name(), parameter.is_tunable(), phase)?;
                    set_parameter(parameter, &mut parameters, &mut initial_state, f64::from(value != 0));
                }
                Variable::Output(output) if matches!(output_source(output), OutputSource::Contact(_)) => {
                    return Err(fmi_layer::output_not_settable(output.name()))
                }
                other => fail!("{} is a Real: it is set with fmi2SetReal (fmi3SetFloat64)", other.name()),
            }
        }
        self.apply_parameters(phase, parameters, initial_state)
    }

    /// Brings the mode up to date at `time` (the inputs as set, not ramped) and reports it.
    pub(super) fn settle(&mut self, time: f64, notes: &mut Notes) -> CallResult {
        self.vehicle.settle(&self.inputs, &InputVector::zeros());
        self.report_events(time, None, notes);
        Ok(())
    }

    /// The last step's (or settling's) events, from `time` on; `step_end` is where the step ended.
    #[cold]
    pub(super) fn report_events(&self, time: f64, step_end: Option<f64>, notes: &mut Notes) {
        for event in self.vehicle.events() {
            let at = time + event.at;
            let side = event.side.name();
            match event.change {
                Change::NegativeLoad => {
                    let now = self.vehicle.signal(Signal::tyre_load(event.side), &self.inputs);
                    let contact = [Output::contact_l, Output::contact_r][event.side as usize].name();
                    let end = step_end.map_or(String::new(), |end| format!(" at the end of the step, t = {end} s"));
                    notes.warning(&format!(
                        "the {side} tyre's load falls below zero at t = {at} s ({now:.6e} N{end}): the study's linear tyre pulls the wheel down, which no tyre can; the results are outside the model's validity while {contact} is false (set tyre_lift_off = true for a wheel that leaves the road)"
                    ));
                }
                Change::Tyre(from, to) if notes.logs_events() => {
                    notes.event(&format!("t = {at} s: {side} tyre {from} -> {to}"))
                }
                Change::Stop(from, to) if notes.logs_events() => {
                    notes.event(&format!("t = {at} s: {side} stop {from} -> {to}"))
                }
                _ => {}
            }
        }
    }
}
