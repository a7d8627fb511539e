//! The physics: the 4-DOF roll-plane half-vehicle as a piecewise-linear system (linear in each mode
//! of its tyres and bump stops), integrated exactly. Pure Rust on nalgebra; it knows nothing of FMI.

mod balancing;
mod comfort;
mod discretize;
mod events;
mod mode;
mod params;
mod state_space;
mod switching;
mod vibration;

use std::fmt;

pub use comfort::{
    Comfort, ComfortState, ComfortVector, Quantity as ComfortQuantity, CONTINUOUS as COMFORT_STATES, RUNNING_TIME,
};
pub use discretize::{Discretization, DiscretizationCache};
pub use events::{Change, Event, MAX_SWITCHES_PER_STEP};
pub use mode::{Mode, Side, SideMode, Stop, Tyre};
pub use params::{InvalidParameter, Parameters, Requirement, MAX_SEAT_OFFSET};
pub use state_space::{
    InputChannel, InputVector, Signal, State, StateSpace, StateVector, SystemArray, INPUTS, SIGNALS, STATES,
};
pub use switching::FUNCTIONS as SWITCHING_FUNCTIONS;
pub use vibration::{ModalError, NaturalModes, MODES, RESOLUTION};

/// The largest rate (entry of A, in 1/s or 1/s²) a parameter set may give. The Defender's fastest
/// is ~2500 s⁻²; far beyond that the parameters are off by orders of magnitude (a unit slip), and
/// near f64's range the exponential's powers overflow.
pub const MAX_RATE: f64 = 1e12;

/// The largest ‖A‖·h a step may have: beyond it the exponential would need ever more squarings
/// and its powers could overflow (h up to ~4·10⁸ s for the Defender).
pub const MAX_STIFFNESS_TIMES_STEP: f64 = 1e12;

/// Parameters the model refuses.
#[derive(Clone, Debug, PartialEq)]
pub enum ParameterError {
    /// One parameter breaks its own rule.
    Invalid(InvalidParameter),
    /// Each valid on its own, together they give a rate (an entry of A, or of B: a rate per unit
    /// input) beyond [`MAX_RATE`].
    OutOfRange { matrix: &'static str, largest: f64, parameters: Box<Parameters> },
    /// Each valid on its own, together they give an entry of A, B, C or D that is not finite.
    NotFinite { matrix: &'static str, row: usize, column: usize, value: f64, parameters: Box<Parameters> },
}

/// The parameters as the FMU names them, for messages.
fn listed(parameters: &Parameters) -> String {
    let names: Vec<String> = parameters.rules().iter().map(|(name, value, _)| format!("{name} = {value:e}")).collect();
    names.join(", ")
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Invalid(invalid) => invalid.fmt(f),
            Self::OutOfRange { matrix, largest, parameters } => write!(
                f,
                "the parameters give a rate of {largest:e} in the system matrix {matrix} (the Defender's is ~2.5e3, the limit {MAX_RATE:e}): a mass, inertia, stiffness or damping is off by orders of magnitude ({})",
                listed(parameters)
            ),
            Self::NotFinite { matrix, row, column, value, parameters } => write!(
                f,
                "the parameters give {matrix}[{row}][{column}] = {value} in the system matrices, which is not finite: their products or quotients overflow ({})",
                listed(parameters)
            ),
        }
    }
}

impl std::error::Error for ParameterError {}

impl From<InvalidParameter> for ParameterError {
    fn from(invalid: InvalidParameter) -> Self {
        Self::Invalid(invalid)
    }
}

/// A step the model cannot take; the state is unchanged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepError {
    /// Not finite, or not > 0.
    InvalidSize(f64),
    /// Beyond [`MAX_STIFFNESS_TIMES_STEP`] for these parameters, or beyond 10⁶ panels of the
    /// comfort quadrature.
    TooLong { h: f64, longest: f64 },
    /// The new state would not be finite: inputs or state of absurd size overflowed.
    Overflow,
    /// No exact step matrices for this step: see [`exact_lti::ExactStepError`].
    Exact(exact_lti::ExactStepError),
    /// More mode switches in one step than [`MAX_SWITCHES_PER_STEP`]: the mode chatters.
    TooManySwitches { at: f64 },
    /// With lift-off or stops, a step too long to search for switches (10⁴ sub-steps of 1/ω).
    TooLongForSwitches { h: f64, longest: f64 },
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidSize(h) => write!(f, "step size {h} is invalid: it must be finite and > 0"),
            Self::TooLong { h, longest } => {
                write!(
                    f,
                    "step size {h:e} s is too long for an exact step with these parameters (at most {longest:e} s)"
                )
            }
            Self::Overflow => write!(f, "the step overflows: the inputs or the state are too large to compute with"),
            Self::Exact(error) => write!(f, "no exact step of this size: {error}"),
            Self::TooLongForSwitches { h, longest } => write!(
                f,
                "step size {h:e} s is too long to locate the tyre and stop switches in (at most {longest:e} s with tyre_lift_off or bump stops)"
            ),
            Self::TooManySwitches { at } => write!(
                f,
                "more than {MAX_SWITCHES_PER_STEP} switches of the tyre or stop modes in one step, the last {at:e} s into it: the mode chatters (check the tyre and stop parameters)"
            ),
        }
    }
}

impl std::error::Error for StepError {}

/// The half-vehicle: parameters, the equations of its current mode, their exact discretisations,
/// the state and what it has reported.
#[derive(Clone, Debug)]
pub struct HalfVehicle {
    parameters: Parameters,
    mode: Mode,
    /// The equations of `mode`.
    system: StateSpace,
    switching: switching::SwitchingFunctions,
    /// The functions whose sign change ends `mode`.
    watched: switching::WatchList,
    /// The longest sub-step over which a switch is looked for in `mode` (1/ω, ω a bound on its
    /// fastest rate).
    longest_substep: f64,
    /// The longest step the stiffest mode allows ([`MAX_STIFFNESS_TIMES_STEP`] over its largest
    /// rate, or fewer than 10⁶ comfort panels), kept: every step compares with it.
    longest_step: f64,
    cache: DiscretizationCache,
    state: StateVector,
    /// With the linear tyre: whether each side's load crossing below zero has been reported.
    negative_load_reported: [bool; 2],
    /// The mode switches of the last step, in order.
    events: events::EventLog,
    /// The ISO 2631-1 filters and statistics along the trajectory.
    comfort: Comfort,
}

impl HalfVehicle {
    /// At static equilibrium, both wheels on the road.
    pub fn new(parameters: Parameters) -> Result<Self, ParameterError> {
        let longest_step = Self::check(&parameters)?;
        let mode = Mode::STUDY;
        let system = StateSpace::of_mode(&parameters, mode);
        Ok(Self {
            longest_step,
            longest_substep: events::longest_substep(&system),
            watched: switching::WatchList::of(&mode, parameters.tyre_lift_off, parameters.has_bump_stops(), [false; 2]),
            switching: switching::SwitchingFunctions::new(&parameters),
            system,
            mode,
            parameters,
            cache: DiscretizationCache::default(),
            state: StateVector::zeros(),
            negative_load_reported: [false; 2],
            events: events::EventLog::default(),
            comfort: Comfort::new(parameters.y_seat, parameters.comfort),
        })
    }

    /// Checks valid `parameters` in their stiffest mode (both wheels on the road, both
    /// suspensions on a stop) and returns the longest step it allows: [`MAX_STIFFNESS_TIMES_STEP`]
    /// over its largest rate (an entry of A), or the comfort quadrature's limit.
    /// Public for tools that judge parameter sets as the FMU does without building a model
    /// (crates/spectral).
    pub fn check(parameters: &Parameters) -> Result<f64, ParameterError> {
        parameters.validate()?;
        let stop = if parameters.has_bump_stops() { Stop::Jounce } else { Stop::Free };
        let stiffest = Mode([SideMode { tyre: Tyre::Contact, stop }; 2]);
        let system = StateSpace::of_mode(parameters, stiffest);
        if let Some((matrix, row, column, value)) = system.first_non_finite() {
            return Err(ParameterError::NotFinite { matrix, row, column, value, parameters: Box::new(*parameters) });
        }
        let largest_rate = system.largest_rate();
        for (matrix, largest) in [("A", largest_rate), ("B", system.largest_input_gain())] {
            if largest > MAX_RATE {
                return Err(ParameterError::OutOfRange { matrix, largest, parameters: Box::new(*parameters) });
            }
        }
        let exact = MAX_STIFFNESS_TIMES_STEP / largest_rate;
        let longest = if parameters.comfort {
            exact.min(Comfort::longest_step(1.0 / events::longest_substep(&system)))
        } else {
            exact
        };
        Ok(longest)
    }

    pub fn parameters(&self) -> &Parameters {
        &self.parameters
    }

    /// The longest step these parameters allow; a longer one is refused ([`StepError::TooLong`]).
    pub fn longest_step(&self) -> f64 {
        self.longest_step
    }

    /// Takes effect from the next step; an invalid set is refused and nothing changes.
    pub fn set_parameters(&mut self, parameters: Parameters) -> Result<(), ParameterError> {
        if parameters != self.parameters {
            // A new system, step limit and (empty) cache; the state, the mode and what was
            // reported stay (the mode is brought up to date at the next step).
            let mut changed = Self::new(parameters)?;
            changed.state = self.state;
            changed.negative_load_reported = self.negative_load_reported;
            changed.comfort.state = self.comfort.state;
            changed.enter_mode(self.mode.allowed_by(&parameters));
            *self = changed;
        }
        Ok(())
    }

    /// The equations of the current mode.
    pub fn system(&self) -> &StateSpace {
        &self.system
    }

    pub fn mode(&self) -> Mode {
        self.mode
    }

    pub fn state(&self) -> &StateVector {
        &self.state
    }

    pub fn set_state(&mut self, state: StateVector) {
        self.state = state;
    }

    /// The ISO 2631-1 filters and statistics.
    pub fn comfort(&self) -> &Comfort {
        &self.comfort
    }

    /// Model Exchange's comfort: its states, time and peak as the solver moves them.
    pub fn comfort_mut(&mut self) -> &mut Comfort {
        &mut self.comfort
    }

    /// A stored comfort state (an FMU state read back).
    pub fn set_comfort(&mut self, state: ComfortState) {
        self.comfort.state = state;
    }

    /// With the linear tyre: whether each side's load has been reported below zero.
    pub fn negative_load_reported(&self) -> [bool; 2] {
        self.negative_load_reported
    }

    /// A stored mode and report (an FMU state read back), allowed by the parameters.
    pub fn restore(&mut self, mode: Mode, negative_load_reported: [bool; 2]) {
        self.negative_load_reported = negative_load_reported;
        self.enter_mode(mode.allowed_by(&self.parameters));
    }

    /// Switches the equations to `mode` (a no-op if it is the current one).
    fn enter_mode(&mut self, mode: Mode) {
        if mode != self.mode {
            self.mode = mode;
            self.system = StateSpace::of_mode(&self.parameters, mode);
            self.longest_substep = events::longest_substep(&self.system);
        }
        self.watched = switching::WatchList::of(
            &mode,
            self.parameters.tyre_lift_off,
            self.parameters.has_bump_stops(),
            self.negative_load_reported,
        );
    }

    /// The mode switches of the last step (or of the last [`HalfVehicle::settle`]), in order.
    pub fn events(&self) -> &[Event] {
        self.events.as_slice()
    }

    /// Advances the state exactly over `h` with inputs `u` held over the step, or following the
    /// ramp `u + slope·t` when a slope is given, switching modes where the tyres or stops do; on
    /// an error the state is unchanged.
    #[inline]
    pub fn step(&mut self, h: f64, u: &InputVector, slope: Option<&InputVector>) -> Result<(), StepError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(StepError::InvalidSize(h));
        }
        if h > self.longest_step {
            return Err(StepError::TooLong { h, longest: self.longest_step });
        }
        self.events.clear();
        if !self.parameters.tyre_lift_off && !self.parameters.has_bump_stops() {
            // The study's linear model: nothing can switch, one exact step. Its tyre loads are
            // checked at the step's end for the report (a crossing then located exactly).
            let start = self.state;
            let next = self.exact_step(h, &start, u, slope)?;
            self.advance_comfort(&start, u, slope, h)?;
            self.state = next;
            if self.negative_load_reported != [true; 2] {
                let end_inputs = slope.map_or(*u, |slope| u + slope * h);
                let at_end = self.switching.loads(&self.state, &end_inputs);
                if at_end[0].min(at_end[1]) < 0.0 {
                    self.report_negative_loads(&start, h, u, slope, at_end);
                }
            }
            return Ok(());
        }
        let before = (self.state, self.mode, self.negative_load_reported, self.comfort.state);
        let result = self.step_with_switches(h, u, slope);
        if result.is_err() {
            self.state = before.0;
            self.negative_load_reported = before.2;
            self.comfort.state = before.3;
            self.enter_mode(before.1);
            self.events.clear();
        }
        result
    }

    /// The comfort quantities along the piece of length `dt` from `x` in the current mode, inputs
    /// `u + slope·t`.
    #[inline]
    fn advance_comfort(
        &mut self,
        x: &StateVector,
        u: &InputVector,
        slope: Option<&InputVector>,
        dt: f64,
    ) -> Result<(), StepError> {
        let du = slope.copied().unwrap_or_else(InputVector::zeros);
        let mode = (self.mode.dynamics(), &self.system, 1.0 / self.longest_substep);
        self.comfort.advance(mode, x, u, &du, dt)
    }

    /// Brings the mode up to date at the current state and inputs `u` (rates `du`), as at the start
    /// of a step: what Model Exchange's event update does. The switches are in [`HalfVehicle::events`].
    pub fn settle(&mut self, u: &InputVector, du: &InputVector) {
        self.events.clear();
        let x = self.state;
        self.settle_at(0.0, &x, u, du);
    }

    /// The event indicators of Model Exchange: each switching function, signed to be ≥ 0 while the
    /// current mode holds, or 1 where the mode does not watch it.
    pub fn event_indicators(&self, u: &InputVector, indicators: &mut [f64; SWITCHING_FUNCTIONS]) {
        let values = self.switching.values(&self.state, u);
        *indicators = [1.0; SWITCHING_FUNCTIONS];
        for watched in self.watched.as_slice() {
            indicators[watched.function] = watched.sign * values[watched.function];
        }
    }

    /// Whether the wheel on `side` is on the road: its mode with lift-off; with the linear tyre,
    /// whether its load is ≥ 0 (a negative one is outside the model's validity).
    pub fn in_contact(&self, side: Side, u: &InputVector) -> bool {
        if self.parameters.tyre_lift_off {
            !self.mode.off_road(side)
        } else {
            self.signal(Signal::tyre_load(side), u) >= 0.0
        }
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

    /// The load transfer ratio (F_z,l − F_z,r)/(F_z,l + F_z,r), 0 when no tyre carries a load, and
    /// its variation for a variation (δF_z,l, δF_z,r) of the loads.
    pub fn load_transfer(&self, u: &InputVector, variation: Option<(f64, f64)>) -> f64 {
        let [left, right] = Side::BOTH.map(|side| self.signal(Signal::tyre_load(side), u));
        let total = left + right;
        if total == 0.0 {
            return 0.0;
        }
        match variation {
            None => (left - right) / total,
            // d[(l − r)/(l + r)] = 2 (r δl − l δr)/(l + r)²
            Some((dl, dr)) => 2.0 * (right * dl - left * dr) / (total * total),
        }
    }
}

/// Whether every value is finite, in one branch: x·0 is ±0 for a finite x and NaN otherwise.
#[inline(always)]
pub fn all_finite(values: &[f64]) -> bool {
    values.iter().map(|x| x * 0.0).sum::<f64>() == 0.0
}
