//! A Model Exchange (or Co-Simulation) instance of the linked library, as a C master drives it, and
//! a master's explicit Euler solver.

use std::ptr::null_mut;

use fmi_sys::fmi2::*;
use halfvehicleroll::fmi2::exports::*;
use halfvehicleroll::variables::{CONTINUOUS_STATES, GUID};

use crate::cases::Case;
use crate::common::physics::INPUTS;
use crate::common::{self, errors_of, instantiate, unique_name};
use crate::described::vrs;
use crate::{bits, OK};

/// An instance of the linked library with the recording logger, freed on drop.
pub struct Instance {
    pub c: fmi2Component,
    name: String,
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl Instance {
    pub fn new(fmu_type: fmi2Type, prefix: &str) -> Self {
        let name = unique_name(prefix, '~');
        let (c, callbacks) = instantiate(&name, GUID, fmu_type);
        assert!(!c.is_null(), "fmi2Instantiate {name}");
        Self { c, name, _callbacks: callbacks }
    }

    pub fn me(prefix: &str) -> Self {
        Self::new(fmi2Type_fmi2ModelExchange, prefix)
    }

    /// A Model Exchange instance in continuous-time mode at `case`: its parameters and initial
    /// state (the `_start` parameters) set before initialisation, its inputs after.
    pub fn me_at(case: &Case, start: f64, prefix: &str) -> Self {
        let fmu = Self::me(prefix);
        let (parameters, values) = case.parameter_values();
        assert_eq!(fmu.set_vrs(&parameters, &values), OK, "{:?}", fmu.errors());
        fmu.initialize(start);
        fmu.enter_continuous_time_mode();
        assert_eq!(fmu.set(&INPUTS, &case.u), OK);
        fmu
    }

    /// A Co-Simulation instance at `case`, in stepComplete.
    pub fn cs_at(case: &Case, prefix: &str) -> Self {
        let fmu = Self::new(fmi2Type_fmi2CoSimulation, prefix);
        let (parameters, values) = case.parameter_values();
        assert_eq!(fmu.set_vrs(&parameters, &values), OK);
        unsafe {
            assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
            assert_eq!(fmu.set(&INPUTS, &case.u), OK);
            assert!(matches!(fmi2ExitInitializationMode(fmu.c), OK | fmi_sys::fmi2::fmi2Status_fmi2Warning));
        }
        fmu
    }

    /// From instantiated to event mode, with the event iteration done. A random case may start
    /// with a tyre's load below zero: the linear tyre's warning then comes with the first mode.
    pub fn initialize(&self, start: f64) {
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, start, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(self.c), OK);
            assert!(matches!(fmi2ExitInitializationMode(self.c), OK | fmi_sys::fmi2::fmi2Status_fmi2Warning));
        }
        assert_eq!(self.new_discrete_states(), Ok([0; 5]), "no events: {:?}", self.errors());
    }

    pub fn enter_continuous_time_mode(&self) {
        assert_eq!(unsafe { fmi2EnterContinuousTimeMode(self.c) }, OK);
    }

    /// fmi2NewDiscreteStates: newDiscreteStatesNeeded, terminateSimulation,
    /// nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged, nextEventTimeDefined.
    pub fn new_discrete_states(&self) -> Result<[fmi2Boolean; 5], fmi2Status> {
        let mut info = fmi2EventInfo {
            newDiscreteStatesNeeded: 7,
            terminateSimulation: 7,
            nominalsOfContinuousStatesChanged: 7,
            valuesOfContinuousStatesChanged: 7,
            nextEventTimeDefined: 7,
            nextEventTime: f64::NAN,
        };
        match unsafe { fmi2NewDiscreteStates(self.c, &mut info) } {
            OK => Ok([
                info.newDiscreteStatesNeeded,
                info.terminateSimulation,
                info.nominalsOfContinuousStatesChanged,
                info.valuesOfContinuousStatesChanged,
                info.nextEventTimeDefined,
            ]),
            status => Err(status),
        }
    }

    pub fn set_vrs(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn set(&self, names: &[&str], values: &[f64]) -> fmi2Status {
        self.set_vrs(&vrs(names), values)
    }

    pub fn get(&self, names: &[&str]) -> Result<Vec<f64>, fmi2Status> {
        let vrs = vrs(names);
        let mut values = vec![f64::NAN; vrs.len()];
        match unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) } {
            OK => Ok(values),
            status => Err(status),
        }
    }

    pub fn set_time(&self, time: f64) -> fmi2Status {
        unsafe { fmi2SetTime(self.c, time) }
    }

    pub fn set_states(&self, x: &[f64]) -> fmi2Status {
        unsafe { fmi2SetContinuousStates(self.c, x.as_ptr(), x.len()) }
    }

    /// One of the getters of an array of nx: the vehicle's eight, then the comfort states.
    pub fn array(
        &self,
        getter: unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status,
    ) -> Result<Vec<f64>, fmi2Status> {
        let mut values = vec![f64::NAN; CONTINUOUS_STATES.len()];
        match unsafe { getter(self.c, values.as_mut_ptr(), values.len()) } {
            OK => Ok(values),
            status => Err(status),
        }
    }

    pub fn states(&self) -> Result<Vec<f64>, fmi2Status> {
        self.array(fmi2GetContinuousStates)
    }

    pub fn derivatives(&self) -> Result<Vec<f64>, fmi2Status> {
        self.array(fmi2GetDerivatives)
    }

    pub fn nominals(&self) -> Result<Vec<f64>, fmi2Status> {
        self.array(fmi2GetNominalsOfContinuousStates)
    }

    /// Every Real variable's value, as bits.
    pub fn all_bits(&self) -> Vec<u64> {
        common::all_real_bits(self.c).expect("all values readable")
    }

    pub fn save(&self) -> fmi2FMUstate {
        let mut state = null_mut();
        assert_eq!(unsafe { fmi2GetFMUstate(self.c, &mut state) }, OK);
        state
    }

    pub fn errors(&self) -> Vec<String> {
        errors_of(&self.name)
    }

    pub fn assert_error_mentions(&self, words: &[&str], context: &str) {
        let errors = self.errors();
        assert!(
            errors.iter().any(|m| words.iter().all(|w| m.contains(w))),
            "{context}: no error message with {words:?} in {errors:?}"
        );
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// A master's explicit Euler solver for `steps` steps of `h` from `t0` on the sinusoidal road:
/// the derivatives it was given and the states it ends at, as bits.
pub fn solve(fmu: &Instance, t0: f64, steps: usize, h: f64) -> Vec<u64> {
    let mut record = Vec::new();
    for n in 0..steps {
        let t = t0 + n as f64 * h;
        assert_eq!(fmu.set_time(t), OK);
        assert_eq!(fmu.set(&INPUTS[..4], &common::sinusoidal_road(t)), OK);
        let x = fmu.states().unwrap();
        let dx = fmu.derivatives().unwrap();
        let next: Vec<f64> = x.iter().zip(&dx).map(|(x, dx)| x + h * dx).collect();
        assert_eq!(fmu.set_states(&next), OK);
        let (mut event, mut terminate) = (7, 7);
        assert_eq!(unsafe { fmi2CompletedIntegratorStep(fmu.c, 1, &mut event, &mut terminate) }, OK);
        assert_eq!((event, terminate), (0, 0), "no events, no end");
        record.extend(bits(&dx));
    }
    record.extend(bits(&fmu.states().unwrap()));
    record
}
