//! The instance's Model Exchange part: the master's solver owns the time and the continuous
//! states; the FMU evaluates its right-hand side where it is told, and updates its mode at events.

use super::Instance;
use crate::error::CallResult;
use crate::fail;
use crate::model::{Model, Notes};
use crate::state_machine::{Interface, Phase};

impl<M: Model> Instance<M> {
    /// Model Exchange's; Co-Simulation here has no event mode (hasEventMode is false, and an
    /// instance with eventModeUsed is refused).
    pub fn enter_event_mode(&mut self) -> CallResult {
        if self.interface() == Interface::CoSimulation {
            fail!("this instance was instantiated with eventModeUsed = false: Co-Simulation here has no event mode");
        }
        self.simulation.phase = Phase::EventMode;
        Ok(())
    }

    pub fn enter_continuous_time_mode(&mut self) {
        self.simulation.phase = Phase::ContinuousTimeMode;
    }

    /// `fmi2SetTime`: any finite time from the start on (a solver may go back after a rejected step).
    pub fn set_time(&mut self, time: f64) -> CallResult {
        let start = self.simulation.experiment.start_time;
        if !(time.is_finite() && time >= start) {
            fail!("time = {time} must be finite and not before the startTime {start}");
        }
        self.simulation.time = time;
        self.simulation.model.set_time(time, start);
        Ok(())
    }

    /// `fmi2CompletedIntegratorStep`: the model's part of an accepted step.
    pub fn completed_integrator_step(&mut self) -> CallResult {
        self.simulation.model.completed_integrator_step(self.simulation.time)
    }

    pub fn set_continuous_states(&mut self, states: &[f64]) -> CallResult {
        self.check_state_count(states.len(), "nx")?;
        if let Some((i, x)) = states.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            fail!("x[{i}] = {x} is not a finite number");
        }
        self.simulation.model.set_continuous_states(states)
    }

    pub fn continuous_states(&self, states: &mut [f64]) -> CallResult {
        self.check_state_count(states.len(), "nx")?;
        self.simulation.model.continuous_states(states)
    }

    pub fn derivatives(&self, derivatives: &mut [f64]) -> CallResult {
        self.check_state_count(derivatives.len(), "nx")?;
        self.simulation.model.derivatives(self.simulation.time, derivatives)
    }

    pub fn nominals_of_continuous_states(&self, nominals: &mut [f64]) -> CallResult {
        self.check_state_count(nominals.len(), "nx")?;
        self.simulation.model.nominals_of_continuous_states(nominals)
    }

    pub fn event_indicators(&self, indicators: &mut [f64]) -> CallResult {
        if indicators.len() != M::EVENT_INDICATORS {
            fail!("ni = {}, but this FMU has {} event indicators", indicators.len(), M::EVENT_INDICATORS);
        }
        if indicators.is_empty() {
            return Ok(());
        }
        self.simulation.model.event_indicators(self.simulation.time, indicators)
    }

    /// `fmi2NewDiscreteStates`: the model's event update.
    pub fn new_discrete_states(&mut self) -> CallResult {
        let time = self.simulation.time;
        self.simulation.model.update_discrete_states(time, &mut Notes::new(&self.logger, &mut self.status))
    }

    fn check_state_count(&self, n: usize, what: &str) -> CallResult {
        if n != M::CONTINUOUS_STATES {
            fail!("{what} = {n}, but this FMU has {} continuous states", M::CONTINUOUS_STATES);
        }
        Ok(())
    }
}
