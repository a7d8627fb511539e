//! The physics: the 4-DOF roll-plane half-vehicle as a linear system, integrated exactly.
//! Pure Rust on nalgebra; it knows nothing of FMI.

mod discretize;
mod params;
mod state_space;

use std::fmt;

pub use discretize::{Discretization, DiscretizationCache};
pub use params::{InvalidParameter, Parameters, Requirement};
pub use state_space::{Input, InputVector, Signal, State, StateSpace, StateVector, INPUTS, SIGNALS, STATES};

/// A step size the model cannot take.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InvalidStep(pub f64);

impl fmt::Display for InvalidStep {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "step size {} is invalid: it must be finite and > 0", self.0)
    }
}

impl std::error::Error for InvalidStep {}

/// The half-vehicle: parameters, their state-space form, its exact discretisations and the state.
#[derive(Clone, Debug)]
pub struct HalfVehicle {
    parameters: Parameters,
    system: StateSpace,
    cache: DiscretizationCache,
    state: StateVector,
}

impl HalfVehicle {
    /// At static equilibrium.
    pub fn new(parameters: Parameters) -> Result<Self, InvalidParameter> {
        parameters.validate()?;
        Ok(Self {
            system: StateSpace::new(&parameters),
            parameters,
            cache: DiscretizationCache::default(),
            state: StateVector::zeros(),
        })
    }

    pub fn parameters(&self) -> &Parameters {
        &self.parameters
    }

    /// Takes effect from the next step; an invalid set is refused and nothing changes.
    pub fn set_parameters(&mut self, parameters: Parameters) -> Result<(), InvalidParameter> {
        parameters.validate()?;
        if parameters != self.parameters {
            self.parameters = parameters;
            self.system = StateSpace::new(&parameters);
            self.cache.clear();
        }
        Ok(())
    }

    pub fn system(&self) -> &StateSpace {
        &self.system
    }

    pub fn state(&self) -> &StateVector {
        &self.state
    }

    pub fn set_state(&mut self, state: StateVector) {
        self.state = state;
    }

    /// Advances the state exactly over `h` with inputs `u + u_slope·t` over the step.
    pub fn step(&mut self, h: f64, u: &InputVector, u_slope: &InputVector) -> Result<(), InvalidStep> {
        if !(h.is_finite() && h > 0.0) {
            return Err(InvalidStep(h));
        }
        let exact = self.cache.get(&self.system, h);
        // Held inputs skip the ramp term: that is a third of the arithmetic of a step.
        self.state = if u_slope.iter().all(|&slope| slope == 0.0) {
            exact.step_held(&self.state, u)
        } else {
            exact.step(&self.state, u, u_slope)
        };
        Ok(())
    }

    /// (z̈_v, θ̈_v, z̈_a, θ̈_a) at the current state with inputs `u`.
    #[inline]
    pub fn accelerations(&self, u: &InputVector) -> nalgebra::Vector4<f64> {
        self.system.accelerations(&self.state, u)
    }

    /// An output signal at the current state with inputs `u`.
    #[inline]
    pub fn signal(&self, signal: Signal, u: &InputVector) -> f64 {
        self.system.signal(signal, &self.state, u)
    }
}
