//! ISO 2631-1 comfort on the exact trajectory: the weighting filters Wk (vertical, at the body's
//! centre and at a seat) and We (roll) appended to each mode's state space and integrated with it
//! exactly, and the statistics of the weighted signals (overall r.m.s., running r.m.s. by the
//! standard's Eq. (3) with its maximum MTVV, and VDV) by Gauss–Legendre panels on the exact
//! solution (docs/model.md, "ISO 2631-1 comfort").

mod exchange;
mod panel;

pub use exchange::{ComfortVector, CONTINUOUS};

use exact_lti::ExactStepError;
use iso2631::{Filter, Stage, Weighting};
use nalgebra::SVector;

use super::discretize::AUGMENTED;
use super::state_space::{InputVector, Signal, StateSpace, StateVector, INPUTS, STATES};
use super::{all_finite, Discretization, StepError};
use panel::{augmented, columns, rule, Panel, SignalRow, NODES, PANEL_RATE};

/// The running r.m.s.'s integration time τ [s] (ISO 2631-1 6.3.1 recommends 1 s).
pub const RUNNING_TIME: f64 = 1.0;

/// The most panels one step may have: a step of more than 10⁶ panels (about 1000 s for the
/// Defender, whose panels are ~1 ms) is refused rather than integrated for seconds.
const MAX_PANELS: f64 = 1e6;

/// Wk's states.
const WK: usize = 8;
/// We's states.
const WE: usize = 6;
/// The augmented sizes of a channel: vehicle, filter, inputs, slopes, constant.
const WK_AUGMENTED: usize = STATES + WK + 2 * INPUTS + 1;
const WE_AUGMENTED: usize = STATES + WE + 2 * INPUTS + 1;

/// A comfort output.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// Wk(z̈_v) [m/s²].
    AwZ,
    /// Wk(z̈_v + y_seat θ̈_v) [m/s²].
    AwSeat,
    /// We(θ̈_v) [rad/s²].
    AwRoll,
    AwZRms,
    AwSeatRms,
    AwRollRms,
    /// ISO 2631-1 Eq. (3), τ = [`RUNNING_TIME`].
    AwZRunningRms,
    /// The maximum of the running r.m.s. since the start.
    AwZMtvv,
    /// (∫aw_z⁴ dt)^{1/4} [m/s^1.75].
    VdvZ,
}

/// Everything comfort remembers: part of an FMU state, cleared by a reset, kept by a parameter
/// change.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComfortState {
    pub w_z: SVector<f64, WK>,
    pub w_seat: SVector<f64, WK>,
    pub w_roll: SVector<f64, WE>,
    /// Time integrated since the start [s].
    pub duration: f64,
    /// ∫aw² dt of aw_z, aw_seat, aw_roll.
    pub squares: [f64; 3],
    /// ∫aw_z⁴ dt.
    pub fourth_powers: f64,
    /// The running mean square m = (1/τ)∫aw_z²(t) e^{(t−t₀)/τ} dt.
    pub running: f64,
    /// Its maximum since the start.
    pub peak: f64,
}

impl ComfortState {
    /// The number of f64 in [`ComfortState::floats`].
    pub const FLOATS: usize = 2 * WK + WE + 7;

    /// Filters at rest (the vehicle starts at static equilibrium, z̈ = 0), nothing integrated.
    pub const AT_REST: Self = Self {
        w_z: SVector::from_array_storage(nalgebra::ArrayStorage([[0.0; WK]])),
        w_seat: SVector::from_array_storage(nalgebra::ArrayStorage([[0.0; WK]])),
        w_roll: SVector::from_array_storage(nalgebra::ArrayStorage([[0.0; WE]])),
        duration: 0.0,
        squares: [0.0; 3],
        fourth_powers: 0.0,
        running: 0.0,
        peak: 0.0,
    };

    /// The numbers in a fixed order, for an FMU state.
    pub fn floats(&self) -> [f64; Self::FLOATS] {
        let mut out = [0.0; Self::FLOATS];
        out[..WK].copy_from_slice(self.w_z.as_slice());
        out[WK..2 * WK].copy_from_slice(self.w_seat.as_slice());
        out[2 * WK..2 * WK + WE].copy_from_slice(self.w_roll.as_slice());
        out[2 * WK + WE..].copy_from_slice(&self.scalars());
        out
    }

    fn scalars(&self) -> [f64; 7] {
        let [z, seat, roll] = self.squares;
        [self.duration, z, seat, roll, self.fourth_powers, self.running, self.peak]
    }

    /// Whether every number is finite, in a few branch-free sums.
    fn is_finite(&self) -> bool {
        all_finite(self.w_z.as_slice())
            & all_finite(self.w_seat.as_slice())
            & all_finite(self.w_roll.as_slice())
            & all_finite(&self.scalars())
    }

    /// The state of [`ComfortState::floats`], or why those numbers are not one (finite, the time
    /// and the peak ≥ 0). The integrals and the running mean square may be a rounding error below
    /// 0 (a Model Exchange solver's states; the outputs clamp them) and the peak below the running
    /// mean square (Model Exchange takes it at the solver's accepted points only).
    pub fn from_floats(floats: &[f64; Self::FLOATS]) -> Result<Self, String> {
        let (w_z, rest) = floats.split_at(WK);
        let (w_seat, rest) = rest.split_at(WK);
        let (w_roll, s) = rest.split_at(WE);
        let state = Self {
            w_z: SVector::from_column_slice(w_z),
            w_seat: SVector::from_column_slice(w_seat),
            w_roll: SVector::from_column_slice(w_roll),
            duration: s[0],
            squares: [s[1], s[2], s[3]],
            fourth_powers: s[4],
            running: s[5],
            peak: s[6],
        };
        if !all_finite(floats) || state.duration < 0.0 || state.peak < 0.0 {
            return Err(format!(
                "stored comfort integrals {s:?} are not a comfort state (finite, the time and the peak >= 0)"
            ));
        }
        Ok(state)
    }
}

/// One cached (mode, panel length): the vehicle's panel step and each channel's panel.
#[derive(Clone, Debug)]
struct Entry {
    key: (u32, u64),
    vehicle: Discretization,
    z: Panel<WK, WK_AUGMENTED>,
    seat: Panel<WK, WK_AUGMENTED>,
    roll: Panel<WE, WE_AUGMENTED>,
    /// The rule's weights over the panel.
    weights: [f64; NODES],
    /// Eq. (3)'s weights: w_i e^{−(L − s_i)/τ}/τ.
    running_weights: [f64; NODES],
    /// e^{−L/τ}.
    decay: f64,
}

/// Entries kept: as the vehicle's cache, a few step sizes in a few modes.
const CACHED: usize = 8;

/// The comfort of one instance: its state, the filters, the seat and the cache of panels for one
/// parameter set.
#[derive(Clone, Debug)]
pub struct Comfort {
    pub state: ComfortState,
    wk: Filter<WK>,
    we: Filter<WE>,
    y_seat: f64,
    /// The `comfort` switch: off, nothing moves (no panels, zero derivatives in Model Exchange).
    on: bool,
    /// The largest |pole| of the two weightings [rad/s].
    filter_rate: f64,
    /// Boxed: ~100 kB, and the model is moved by value.
    cache: Box<[Option<Entry>; CACHED]>,
    oldest: usize,
    last: usize,
}

/// The largest |pole| of a weighting: each stage's denominator s² + ω s/Q + ω² has |poles| = ω.
fn fastest_pole(weighting: Weighting) -> f64 {
    let pole = |stage: Stage| match stage {
        Stage::HighPass { omega1, .. } => omega1,
        Stage::LowPass { omega2, .. } => omega2,
        Stage::Transition { omega4, .. } => omega4,
        Stage::Step { omega6, .. } => omega6,
    };
    weighting.stages().into_iter().map(pole).fold(0.0, f64::max)
}

/// The panel length rounded to 40 significant bits. A master's step sizes t_{k+1} − t_k carry the
/// rounding of its times (a 1 ms grid gives twelve different doubles by t = 5 s, within 6e-13 of
/// each other): rounded, they share one cached panel instead of each costing its exponentials.
/// The filters then advance by the rounded length, a time-scale error below 1e-12 per panel that
/// their finite memory (~1 s) keeps below ~1e-10 of their output, and the integrals by it too; the
/// time T counts the true steps.
fn canonical(length: f64) -> f64 {
    const DROPPED: u32 = 12;
    let bits = length.to_bits();
    f64::from_bits((bits + (1 << (DROPPED - 1))) & !((1 << DROPPED) - 1))
}

/// The largest |pole| of both weightings [rad/s].
fn filter_rate() -> f64 {
    fastest_pole(Weighting::Wk).max(fastest_pole(Weighting::We))
}

impl Comfort {
    /// The longest step the quadrature takes (10⁶ panels) for a vehicle whose eigenvalues are
    /// bounded by `vehicle_rate` [1/s].
    pub fn longest_step(vehicle_rate: f64) -> f64 {
        MAX_PANELS * PANEL_RATE / (4.0 * vehicle_rate.max(filter_rate()))
    }

    /// At rest, for a seat at lateral offset `y_seat` [m]; integrated only if `on`.
    pub fn new(y_seat: f64, on: bool) -> Self {
        Self {
            state: ComfortState::AT_REST,
            wk: iso2631::wk(),
            we: iso2631::we(),
            y_seat,
            on,
            filter_rate: filter_rate(),
            cache: Box::new(std::array::from_fn(|_| None)),
            oldest: 0,
            last: 0,
        }
    }

    /// Integrates the filters and statistics along the vehicle's exact trajectory over `dt` in
    /// one mode (`key` names its dynamics, `system` its equations, `vehicle_rate` bounds its
    /// eigenvalues), from state `x0` with inputs `u0 + du·t`. On an error nothing changed.
    pub fn advance(
        &mut self,
        (key, system, vehicle_rate): (u32, &StateSpace, f64),
        x0: &StateVector,
        u0: &InputVector,
        du: &InputVector,
        dt: f64,
    ) -> Result<(), StepError> {
        if dt <= 0.0 || !self.on {
            return Ok(());
        }
        let rate = vehicle_rate.max(self.filter_rate);
        // One panel is the usual case: no call to ceil (a libm call below SSE4.1) for it.
        let ratio = dt * rate * 4.0 / PANEL_RATE;
        let panels = if ratio <= 1.0 { 1.0 } else { ratio.ceil() };
        if panels > MAX_PANELS {
            // Within the vehicle's longest step only if a mode's rate bound exceeds the stiffest's.
            return Err(StepError::TooLong { h: dt, longest: Self::longest_step(vehicle_rate) });
        }
        let length = canonical(dt / panels);
        let slot = self.entry(key, system, length).map_err(StepError::Exact)?;
        let entry = self.cache[slot].as_ref().expect("filled by entry()");
        let mut next = self.state;
        let held = du.iter().all(|&slope| slope == 0.0);
        let run = (entry, &self.wk, panels as usize, held);
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU has AVX, just checked.
            unsafe { next.advance_panels_avx(run, x0, u0, du) };
        } else {
            next.advance_panels(run, x0, u0, du);
        }
        #[cfg(not(target_arch = "x86_64"))]
        next.advance_panels(run, x0, u0, du);
        next.duration += dt;
        if !next.is_finite() {
            return Err(StepError::Overflow);
        }
        self.state = next;
        Ok(())
    }

    /// The cache slot for (`key`, `length`), filled on a miss.
    #[inline]
    fn entry(&mut self, key: u32, system: &StateSpace, length: f64) -> Result<usize, ExactStepError> {
        let key = (key, length.to_bits());
        let holds = |entry: &Option<Entry>| entry.as_ref().is_some_and(|e| e.key == key);
        if !holds(&self.cache[self.last]) {
            self.last = match self.cache.iter().position(holds) {
                Some(slot) => slot,
                None => self.fill(key, system, length)?,
            };
        }
        Ok(self.last)
    }

    #[inline(never)]
    fn fill(&mut self, key: (u32, u64), system: &StateSpace, length: f64) -> Result<usize, ExactStepError> {
        let row = |signal: Signal| {
            let (c, d, offset) = system.signal_row(signal);
            SignalRow { c, d, offset }
        };
        let (z, roll) = (row(Signal::ZvDdot), row(Signal::ThetaVDdot));
        let seat = SignalRow {
            c: z.c + roll.c * self.y_seat,
            d: z.d + roll.d * self.y_seat,
            offset: z.offset + roll.offset * self.y_seat,
        };
        let mut weights = [0.0; NODES];
        let mut running_weights = [0.0; NODES];
        for (i, (s, w)) in rule(length).into_iter().enumerate() {
            weights[i] = w;
            running_weights[i] = w * (-(length - s) / RUNNING_TIME).exp() / RUNNING_TIME;
        }
        let entry = Entry {
            key,
            vehicle: Discretization::new::<AUGMENTED>(&system.a, &system.b, &system.e, length)?,
            z: Panel::new(system, &z, &self.wk, length)?,
            seat: Panel::new(system, &seat, &self.wk, length)?,
            roll: Panel::new(system, &roll, &self.we, length)?,
            weights,
            running_weights,
            decay: (-length / RUNNING_TIME).exp(),
        };
        let slot = self.oldest;
        self.cache[slot] = Some(entry);
        self.oldest = (slot + 1) % CACHED;
        Ok(slot)
    }

    /// The value of a comfort output.
    pub fn value(&self, quantity: Quantity) -> f64 {
        let s = &self.state;
        // Clamped at 0: a Model Exchange solver's integrals may stray a rounding error below it.
        let rms = |square: f64| if s.duration > 0.0 { (square.max(0.0) / s.duration).sqrt() } else { 0.0 };
        match quantity {
            Quantity::AwZ => self.wk.c.dot(&s.w_z.transpose()),
            Quantity::AwSeat => self.wk.c.dot(&s.w_seat.transpose()),
            Quantity::AwRoll => self.we.c.dot(&s.w_roll.transpose()),
            Quantity::AwZRms => rms(s.squares[0]),
            Quantity::AwSeatRms => rms(s.squares[1]),
            Quantity::AwRollRms => rms(s.squares[2]),
            Quantity::AwZRunningRms => s.running.max(0.0).sqrt(),
            Quantity::AwZMtvv => s.peak.sqrt(),
            Quantity::VdvZ => s.fourth_powers.max(0.0).sqrt().sqrt(),
        }
    }

    /// The time derivative of a comfort output, given the weighted signals' inputs now (z̈_v and
    /// θ̈_v from the current state and inputs). Where a statistic is 0 its rate is 0 (the square
    /// root's one-sided rate there is unbounded or undefined), and 0 with the `comfort` switch off.
    pub fn rate(&self, quantity: Quantity, zv_ddot: f64, theta_v_ddot: f64) -> f64 {
        if !self.on {
            return 0.0;
        }
        let s = &self.state;
        let aw_z = self.value(Quantity::AwZ);
        let over = |numerator: f64, value: f64| if value > 0.0 { numerator / value } else { 0.0 };
        let rms_rate = |aw: f64, rms: f64| over(aw * aw - rms * rms, 2.0 * rms * s.duration);
        let running = self.value(Quantity::AwZRunningRms);
        let running_rate = over(aw_z * aw_z - s.running, 2.0 * RUNNING_TIME * running);
        match quantity {
            Quantity::AwZ => weighted_rate(&self.wk, &s.w_z, zv_ddot),
            Quantity::AwSeat => weighted_rate(&self.wk, &s.w_seat, zv_ddot + self.y_seat * theta_v_ddot),
            Quantity::AwRoll => weighted_rate(&self.we, &s.w_roll, theta_v_ddot),
            Quantity::AwZRms => rms_rate(aw_z, self.value(quantity)),
            Quantity::AwSeatRms => rms_rate(self.value(Quantity::AwSeat), self.value(quantity)),
            Quantity::AwRollRms => rms_rate(self.value(Quantity::AwRoll), self.value(quantity)),
            Quantity::AwZRunningRms => running_rate,
            Quantity::AwZMtvv if s.running >= s.peak && running_rate > 0.0 => running_rate,
            Quantity::AwZMtvv => 0.0,
            Quantity::VdvZ => over(aw_z.powi(4), 4.0 * self.value(quantity).powi(3)),
        }
    }
}

/// d/dt (c w) = c (a w + b s) for a filter in state `w` driven by `input`.
fn weighted_rate<const N: usize>(filter: &Filter<N>, w: &SVector<f64, N>, input: f64) -> f64 {
    filter.c.dot(&(filter.a * w + filter.b * input).transpose())
}

/// What [`ComfortState::advance_panels`] runs: the cached panel, Wk, the number of panels and
/// whether the inputs are held.
type Run<'a> = (&'a Entry, &'a Filter<WK>, usize, bool);

impl ComfortState {
    /// [`ComfortState::advance_panels`] compiled with AVX: the same operations in the same order
    /// (no fused multiply-adds), so the same bits, on twice as wide registers.
    ///
    /// # Safety
    /// The CPU must have AVX.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn advance_panels_avx(&mut self, run: Run<'_>, x0: &StateVector, u0: &InputVector, du: &InputVector) {
        self.advance_panels(run, x0, u0, du);
    }

    /// The panels of a piece from vehicle state `x0` with inputs `u0 + du·t`: the vehicle's
    /// state at each panel's start from the panel's own exact step.
    #[inline(always)]
    fn advance_panels(
        &mut self,
        (entry, wk, panels, held): Run<'_>,
        x0: &StateVector,
        u0: &InputVector,
        du: &InputVector,
    ) {
        let length = f64::from_bits(entry.key.1);
        let (mut x, mut u) = (*x0, *u0);
        for j in 0..panels {
            if j > 0 {
                x = entry.vehicle.step(&x, &u, du);
                u = u0 + du * (j as f64 * length);
            }
            self.advance_panel(entry, wk, &x, &u, du, held);
        }
    }

    /// One panel of `entry` from vehicle state `x` with inputs `u + du·t`.
    #[inline(always)]
    fn advance_panel(
        &mut self,
        entry: &Entry,
        wk: &Filter<WK>,
        x: &StateVector,
        u: &InputVector,
        du: &InputVector,
        held: bool,
    ) {
        let aw_start = wk.c.dot(&self.w_z.transpose());
        let z = channel(&entry.z, &mut self.w_z, x, u, du, held);
        let seat = channel(&entry.seat, &mut self.w_seat, x, u, du, held);
        let roll = channel(&entry.roll, &mut self.w_roll, x, u, du, held);
        let aw_end = wk.c.dot(&self.w_z.transpose());
        let (mut squares, mut fourth, mut running) = ([0.0; 3], 0.0, 0.0);
        for i in 0..NODES {
            let (weight, z2) = (entry.weights[i], z[i] * z[i]);
            squares[0] += weight * z2;
            squares[1] += weight * seat[i] * seat[i];
            squares[2] += weight * roll[i] * roll[i];
            fourth += weight * z2 * z2;
            running += entry.running_weights[i] * z2;
        }
        for (total, piece) in self.squares.iter_mut().zip(squares) {
            *total += piece;
        }
        self.fourth_powers += fourth;
        let start = self.running;
        self.running = entry.decay * start + running;
        let length = f64::from_bits(entry.key.1);
        let rate = |aw: f64, m: f64| (aw * aw - m) / RUNNING_TIME;
        let (r0, r1) = (rate(aw_start, start), rate(aw_end, self.running));
        // The Hermite cubic is at most max(m0, m1) + 4/27·L·(|ṁ0| + |ṁ1|) (its basis functions'
        // bounds): look for its interior maximum only when that could raise the peak.
        if start.max(self.running) + 4.0 / 27.0 * length * (r0.abs() + r1.abs()) > self.peak {
            self.peak = self.peak.max(hermite_peak((start, r0), (self.running, r1), length));
        }
    }
}

/// The filter state at the panel's end (written to `w`) and the weighted signal at its nodes.
#[inline(always)]
fn channel<const NF: usize, const K: usize>(
    panel: &Panel<NF, K>,
    w: &mut SVector<f64, NF>,
    x: &StateVector,
    u: &InputVector,
    du: &InputVector,
    held: bool,
) -> [f64; NODES] {
    let z = augmented::<NF, K>(x, w, u, du);
    let (end, values) = panel.apply(&z, columns::<K>(held));
    *w = SVector::from(end);
    values
}

/// The maximum over a panel of length `length` of the cubic Hermite interpolant of m through
/// its values and rates at both ends: where m peaks inside the panel (the end value included).
fn hermite_peak((m0, r0): (f64, f64), (m1, r1): (f64, f64), length: f64) -> f64 {
    // p(t) = m0 + b t + c t² + d t³ on t ∈ [0, 1].
    let (b, dm) = (r0 * length, m1 - m0);
    let c = 3.0 * dm - 2.0 * b - r1 * length;
    let d = -2.0 * dm + b + r1 * length;
    let p = |t: f64| m0 + t * (b + t * (c + t * d));
    // p'(t) = 3d t² + 2c t + b: its roots in (0, 1), by the stable form of the quadratic formula
    // (q = −(c + sign(c)·√(c² − 3db)), roots q/(3d) and b/q).
    let mut peak = m1;
    let mut consider = |t: f64| {
        if t > 0.0 && t < 1.0 {
            peak = peak.max(p(t));
        }
    };
    let discriminant = c * c - 3.0 * d * b;
    if discriminant >= 0.0 {
        let q = -(c + c.signum() * discriminant.sqrt());
        if d != 0.0 {
            consider(q / (3.0 * d));
        }
        if q != 0.0 {
            consider(b / q);
        }
    }
    peak
}

#[cfg(test)]
mod tests;
