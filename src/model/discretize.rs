//! Exact discretisation of ẋ = A x + B u over a step of length h, for inputs that are constant
//! (zero-order hold) or a ramp (first-order hold) over the step.
//!
//! One matrix exponential of the augmented system (Van Loan) gives all three matrices:
//!
//! ```text
//!       ⎡A B 0⎤       ⎡Φ Γ₀ Γ₁⎤
//!   exp(⎢0 0 I⎥ h)  = ⎢0 I  hI⎥ ,   x(h) = Φ x(0) + Γ₀ u(0) + Γ₁ u̇
//!       ⎣0 0 0⎦       ⎣0 0  I ⎦
//! ```
//!
//! for u(t) = u(0) + u̇ t. The exponential costs microseconds, so it is computed once per step size
//! and parameter set and kept in a small cache; a step is then a few matrix-vector products whatever h.

use nalgebra::SMatrix;

use super::state_space::{InputVector, StateSpace, StateVector, INPUTS, STATES};

const AUGMENTED: usize = STATES + 2 * INPUTS;

/// The exact step matrices for one step size.
#[derive(Clone, Debug, PartialEq)]
pub struct Discretization {
    /// State transition Φ = e^{Ah}.
    pub phi: SMatrix<f64, STATES, STATES>,
    /// Response to an input held over the step, Γ₀ = ∫₀ʰ e^{A(h−s)} ds B.
    pub gamma_hold: SMatrix<f64, STATES, INPUTS>,
    /// Response to a unit input slope over the step, Γ₁ = ∫₀ʰ e^{A(h−s)} s ds B.
    pub gamma_ramp: SMatrix<f64, STATES, INPUTS>,
}

impl Discretization {
    /// `h` must be finite, > 0 and within [`super::MAX_STIFFNESS_TIMES_STEP`] of the system (the
    /// caller checks), so that the exponential's powers stay finite.
    pub fn new(system: &StateSpace, h: f64) -> Self {
        let mut m = SMatrix::<f64, AUGMENTED, AUGMENTED>::zeros();
        m.fixed_view_mut::<STATES, STATES>(0, 0).copy_from(&(system.a * h));
        m.fixed_view_mut::<STATES, INPUTS>(0, STATES).copy_from(&(system.b * h));
        m.fixed_view_mut::<INPUTS, INPUTS>(STATES, STATES + INPUTS).fill_diagonal(h);
        let e = m.exp();
        Self {
            phi: e.fixed_view::<STATES, STATES>(0, 0).into_owned(),
            gamma_hold: e.fixed_view::<STATES, INPUTS>(0, STATES).into_owned(),
            gamma_ramp: e.fixed_view::<STATES, INPUTS>(0, STATES + INPUTS).into_owned(),
        }
    }

    /// The state after one step from `x` with inputs `u` held over the step: x ← Φx + Γ₀u.
    pub fn step_held(&self, x: &StateVector, u: &InputVector) -> StateVector {
        self.phi * x + self.gamma_hold * u
    }

    /// The state after one step from `x` with inputs `u + u_slope·t` over the step.
    pub fn step(&self, x: &StateVector, u: &InputVector, u_slope: &InputVector) -> StateVector {
        self.phi * x + self.gamma_hold * u + self.gamma_ramp * u_slope
    }
}

/// How many step sizes are kept: masters alternate between a few (a regular step and a last,
/// shorter one), rarely more.
const CACHED_STEP_SIZES: usize = 4;

/// Discretisations by exact step size, for one parameter set; replaced by a new one when the parameters change.
/// A fixed array, so that stepping never allocates.
#[derive(Clone, Debug, Default)]
pub struct DiscretizationCache {
    entries: [Option<(u64, Discretization)>; CACHED_STEP_SIZES],
    oldest: usize,
    /// Where the last hit was: masters mostly repeat one step size, so look there first.
    last: usize,
}

impl DiscretizationCache {
    /// The discretisation for step size `h`, computed on a miss (replacing the oldest entry).
    #[inline]
    pub fn get(&mut self, system: &StateSpace, h: f64) -> &Discretization {
        let key = h.to_bits();
        // Masters mostly repeat one step size: one comparison with the last hit, the rest out of line.
        if !self.holds(self.last, key) {
            self.last = self.find_or_fill(system, h);
        }
        match &self.entries[self.last] {
            Some((_, discretization)) => discretization,
            None => unreachable!("entry {} holds step size {h}", self.last),
        }
    }

    fn holds(&self, slot: usize, key: u64) -> bool {
        self.entries[slot].as_ref().is_some_and(|(k, _)| *k == key)
    }

    /// The entry that holds `h`, filled on a miss.
    #[inline(never)]
    fn find_or_fill(&mut self, system: &StateSpace, h: f64) -> usize {
        let key = h.to_bits();
        if let Some(slot) = (0..CACHED_STEP_SIZES).find(|&slot| self.holds(slot, key)) {
            return slot;
        }
        let slot = self.oldest;
        self.entries[slot] = Some((key, Discretization::new(system, h)));
        self.oldest = (slot + 1) % CACHED_STEP_SIZES;
        slot
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Parameters;

    fn system() -> StateSpace {
        StateSpace::new(&Parameters { c_t: 200.0, ..Parameters::default() })
    }

    /// Classic RK4 with a tiny internal step: an independent, slow, near-exact reference.
    fn rk4(system: &StateSpace, x0: &StateVector, u: &InputVector, slope: &InputVector, h: f64) -> StateVector {
        let n = 20_000;
        let dt = h / n as f64;
        let f = |t: f64, x: &StateVector| system.derivative(x, &(u + slope * t));
        let mut x = *x0;
        for i in 0..n {
            let t = i as f64 * dt;
            let k1 = f(t, &x);
            let k2 = f(t + dt / 2.0, &(x + k1 * (dt / 2.0)));
            let k3 = f(t + dt / 2.0, &(x + k2 * (dt / 2.0)));
            let k4 = f(t + dt, &(x + k3 * dt));
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        }
        x
    }

    fn relative_error(a: &StateVector, b: &StateVector) -> f64 {
        (a - b).norm() / b.norm()
    }

    #[test]
    fn hold_and_ramp_steps_match_a_fine_rk4_solution() {
        let system = system();
        let x0 = StateVector::from_column_slice(&[0.01, -0.02, 0.003, 0.004, 0.1, -0.2, 0.3, -0.4]);
        let u = InputVector::from_column_slice(&[0.02, -0.01, 0.5, -0.7, 300.0, -120.0]);
        let slope = InputVector::from_column_slice(&[0.3, 0.1, -2.0, 1.0, 1000.0, 50.0]);
        for h in [1e-3, 0.05, 0.4] {
            let exact = Discretization::new(&system, h);
            let zero = InputVector::zeros();
            let held = exact.step(&x0, &u, &zero);
            assert!(relative_error(&held, &rk4(&system, &x0, &u, &zero, h)) < 1e-11, "hold, h = {h}");
            let ramp = exact.step(&x0, &u, &slope);
            assert!(relative_error(&ramp, &rk4(&system, &x0, &u, &slope, h)) < 1e-11, "ramp, h = {h}");
        }
    }

    /// Ten steps of h/10 equal one step of h, from 1 µs to 10 s: the exponential is exact at every
    /// scale, not only where an integrator would be accurate.
    #[test]
    fn one_long_step_equals_many_short_ones() {
        let system = system();
        let x0 = StateVector::from_column_slice(&[0.01, -0.02, 0.003, 0.004, 0.1, -0.2, 0.3, -0.4]);
        let u = InputVector::from_column_slice(&[0.02, -0.01, 0.0, 0.0, 300.0, -120.0]);
        let zero = InputVector::zeros();
        for h in [1e-6, 1e-4, 1e-2, 1.0, 10.0] {
            let long = Discretization::new(&system, h).step(&x0, &u, &zero);
            let short = Discretization::new(&system, h / 10.0);
            let many = (0..10).fold(x0, |x, _| short.step(&x, &u, &zero));
            assert!(relative_error(&long, &many) < 1e-12, "h = {h}: {}", relative_error(&long, &many));
        }
    }

    #[test]
    fn cache_returns_the_same_matrices_and_a_new_cache_recomputes() {
        let system = system();
        let mut cache = DiscretizationCache::default();
        let first = cache.get(&system, 1e-3).clone();
        for h in [2e-3, 3e-3, 4e-3, 5e-3, 1e-3] {
            cache.get(&system, h);
        }
        assert_eq!(cache.get(&system, 1e-3), &first);
        cache = DiscretizationCache::default();
        let other = StateSpace::new(&Parameters { k: 40_000.0, ..Parameters::default() });
        assert_ne!(cache.get(&other, 1e-3), &first);
    }
}
