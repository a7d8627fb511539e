//! RoadProfile as the FMI layer drives it: its parameters select and shape the road, its outputs
//! are the road at the instance's time. Safe Rust over the generated variable table.

use fmi2_layer::state_codec::Reader as StateReader;
use fmi2_layer::{fail, CallError, CallResult, Model, Phase};
use roads::{Profile, RoadSample};

use crate::model::road::{RoadSettings, SelectedRoad};
use crate::variables::{Output, Parameter, Variable, GUID, MODEL_IDENTIFIER};

/// The road behind one instance, and the settings it was built from.
#[derive(Clone, Debug)]
pub struct RoadProfileFmu {
    settings: RoadSettings,
    road: SelectedRoad,
}

/// Where a parameter lives in the settings.
enum Slot<'a> {
    Real(&'a mut f64),
    Integer(&'a mut i32),
}

fn slot(parameter: Parameter, s: &mut RoadSettings) -> Slot<'_> {
    use Slot::{Integer, Real};
    match parameter {
        Parameter::road => Integer(&mut s.road),
        Parameter::V => Real(&mut s.speed),
        Parameter::sinusoid_h => Real(&mut s.sinusoid_h),
        Parameter::sinusoid_lambda => Real(&mut s.sinusoid_lambda),
        Parameter::obstacle_h => Real(&mut s.obstacle_h),
        Parameter::obstacle_L => Real(&mut s.obstacle_l),
        Parameter::obstacle_t1 => Real(&mut s.obstacle_t1),
        Parameter::bumps_h => Real(&mut s.bumps_h),
        Parameter::bumps_L => Real(&mut s.bumps_l),
        Parameter::bumps_t1 => Real(&mut s.bumps_t1),
        Parameter::iso_class => Integer(&mut s.iso_class),
        Parameter::iso_seed => Integer(&mut s.iso_seed),
        Parameter::iso_rho => Real(&mut s.iso_rho),
        Parameter::iso_fade_in => Real(&mut s.iso_fade_in),
    }
}

/// A parameter's value as a number: Integers are exact in an f64.
fn value_of(parameter: Parameter, settings: &RoadSettings) -> f64 {
    let mut copy = *settings;
    match slot(parameter, &mut copy) {
        Slot::Real(value) => *value,
        Slot::Integer(value) => f64::from(*value),
    }
}

/// Which profile and which of its quantities an output is.
fn output_profile(output: Output, sample: &RoadSample) -> Profile {
    match output {
        Output::z0l | Output::dz0l => sample.left,
        Output::z0r | Output::dz0r => sample.right,
    }
}

/// An output's value, and its time derivative, from the road's profile under its wheel.
fn output_value(output: Output, profile: &Profile) -> (f64, f64) {
    match output {
        Output::z0l | Output::z0r => (profile.height, profile.rate),
        Output::dz0l | Output::dz0r => (profile.rate, profile.acceleration),
    }
}

fn resolve(vr: u32) -> CallResult<Variable> {
    fmi2_layer::resolve(vr, Variable::from_value_reference)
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
                Variable::Output(output) => return Err(fmi2_layer::output_not_settable(output.name())),
                Variable::Input(input) => match input {},
            };
            fmi2_layer::check_settable(parameter.name(), parameter.is_tunable(), phase)?;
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
                Variable::Parameter(parameter) if parameter.integer_range().is_none() => {
                    value_of(parameter, &self.settings)
                }
                Variable::Parameter(parameter) => {
                    fail!("{} is an Integer: get it with fmi2GetInteger", parameter.name())
                }
                Variable::Input(input) => match input {},
            };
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
        let mut settings = self.settings;
        for (&vr, value) in references.iter().zip(values.iter_mut()) {
            *value = match resolve(vr)? {
                Variable::Parameter(parameter) => match slot(parameter, &mut settings) {
                    Slot::Integer(integer) => *integer,
                    Slot::Real(_) => fail!("{} is a Real: get it with fmi2GetReal", parameter.name()),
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
            fmi2_layer::first_output_derivative(order, output.name())?;
            *value = output_value(output, &output_profile(output, &sample)).1;
        }
        Ok(())
    }

    /// The road is a function of time alone: there is nothing to integrate.
    fn step(&mut self, _time: f64, _step_size: f64) -> CallResult {
        Ok(())
    }

    fn encode(&self, bytes: &mut Vec<u8>) {
        for parameter in Parameter::ALL {
            bytes.extend_from_slice(&value_of(parameter, &self.settings).to_le_bytes());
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
mod tests {
    use super::*;
    use fmi2_layer::{state_codec, Simulation};

    fn vr(parameter: Parameter) -> u32 {
        parameter.value_reference()
    }

    fn outputs(fmu: &RoadProfileFmu, time: f64) -> [f64; 4] {
        let mut values = [0.0; 4];
        fmu.get_real(time, &Output::ALL.map(Output::value_reference), &mut values).unwrap();
        values
    }

    #[test]
    fn the_default_road_is_the_studys_sinusoidal_road() {
        let fmu = RoadProfileFmu::instantiate().unwrap();
        let (h, omega) = (0.102, 2.0 * std::f64::consts::PI);
        for t in [0.0, 0.1, 0.37, 2.0] {
            let expected = [
                h / 2.0 * ((omega * t).cos() - 1.0),
                h * ((omega * t).cos() - 1.0),
                -h / 2.0 * omega * (omega * t).sin(),
                -h * omega * (omega * t).sin(),
            ];
            let got = outputs(&fmu, t);
            for (g, e) in got.iter().zip(expected) {
                assert!((g - e).abs() <= 1e-12, "t = {t}: {got:?} vs {expected:?}");
            }
        }
    }

    #[test]
    fn types_ranges_and_phases_are_checked_and_a_refused_set_changes_nothing() {
        let mut fmu = RoadProfileFmu::instantiate().unwrap();
        let before = outputs(&fmu, 0.3);
        let err = |r: CallResult| r.unwrap_err().0;
        assert!(err(fmu.set_integer(Phase::Instantiated, &[vr(Parameter::road)], &[7])).contains("[1, 4]"));
        assert!(err(fmu.set_real(Phase::Instantiated, &[vr(Parameter::road)], &[2.0])).contains("fmi2SetInteger"));
        assert!(err(fmu.set_integer(Phase::Instantiated, &[vr(Parameter::V)], &[2])).contains("fmi2SetReal"));
        assert!(err(fmu.set_real(Phase::Instantiated, &[vr(Parameter::V), 1], &[8.0, 0.0])).contains("output"));
        assert!(err(fmu.set_real(Phase::Instantiated, &[vr(Parameter::V)], &[-1.0])).contains("V = -1"));
        assert!(err(fmu.set_real(Phase::StepComplete, &[vr(Parameter::V)], &[10.0])).contains("fixed"));
        assert!(err(fmu.set_real(Phase::Instantiated, &[vr(Parameter::V)], &[f64::INFINITY])).contains("finite"));
        assert!(err(fmu.set_real(Phase::Instantiated, &[999], &[1.0])).contains("999"));
        let mut integers = [0; 1];
        assert!(err(fmu.get_integer(&[vr(Parameter::V)], &mut integers)).contains("Real"));
        assert_eq!(outputs(&fmu, 0.3), before);
        fmu.set_integer(Phase::InitializationMode, &[vr(Parameter::road)], &[2]).unwrap();
        fmu.get_integer(&[vr(Parameter::road)], &mut integers).unwrap();
        assert_eq!(integers, [2]);
    }

    #[test]
    fn output_derivatives_are_the_rates_and_accelerations() {
        let mut fmu = RoadProfileFmu::instantiate().unwrap();
        fmu.set_integer(Phase::Instantiated, &[vr(Parameter::road)], &[4]).unwrap();
        let references = Output::ALL.map(Output::value_reference);
        let (t, dt) = (1.3, 1e-6);
        let mut derivatives = [0.0; 4];
        fmu.get_output_derivatives(t, &references, &[1; 4], &mut derivatives).unwrap();
        let (before, after) = (outputs(&fmu, t - dt), outputs(&fmu, t + dt));
        for i in 0..4 {
            let difference = (after[i] - before[i]) / (2.0 * dt);
            assert!((difference - derivatives[i]).abs() <= 1e-5 * derivatives[i].abs().max(1e-2), "{i}");
        }
        assert!(fmu.get_output_derivatives(t, &references[..1], &[2], &mut derivatives[..1]).is_err());
    }

    #[test]
    fn a_serialized_state_rebuilds_the_same_road() {
        let mut sim = Simulation::<RoadProfileFmu>::new().unwrap();
        let fmu = &mut sim.model;
        fmu.set_integer(Phase::Instantiated, &[vr(Parameter::road), vr(Parameter::iso_seed)], &[4, 77]).unwrap();
        fmu.set_real(Phase::Instantiated, &[vr(Parameter::iso_rho)], &[0.4]).unwrap();
        sim.time = 2.5;
        let bytes = state_codec::encode(&sim);
        let back = state_codec::decode::<RoadProfileFmu>(&bytes).unwrap();
        assert_eq!(outputs(&back.model, back.time), outputs(&sim.model, 2.5));
        assert_eq!(state_codec::encode(&back), bytes);
        let mut bad_class = bytes.clone();
        let at = bytes.len() - 8 - 8 * (Parameter::COUNT - Parameter::iso_class as usize);
        bad_class[at..at + 8].copy_from_slice(&3.5f64.to_le_bytes());
        state_codec::reseal(&mut bad_class);
        assert!(state_codec::decode::<RoadProfileFmu>(&bad_class).unwrap_err().contains("iso_class"));
    }
}
