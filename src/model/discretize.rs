//! The vehicle's exact steps: the shared exact discretisation (`crates/exact-lti`) at the vehicle's
//! numbers of states and inputs.

use super::state_space::{StateSpace, INPUTS, STATES};

/// The size of the augmented matrix that is exponentiated: states, held inputs, input slopes and
/// the constant term.
pub(super) const AUGMENTED: usize = STATES + 2 * INPUTS + 1;

/// The exact step matrices of the vehicle for one step size.
pub type Discretization = exact_lti::Discretization<STATES, INPUTS>;

/// The vehicle's discretisations by step size, for one parameter set.
pub type DiscretizationCache = exact_lti::DiscretizationCache<STATES, INPUTS, AUGMENTED>;

impl StateSpace {
    /// The exact step matrices for step `h` (finite, > 0), or why there are none.
    pub fn discretize(&self, h: f64) -> Result<Discretization, exact_lti::ExactStepError> {
        Discretization::new::<AUGMENTED>(&self.a, &self.b, &self.e, h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{InputVector, Parameters, StateVector};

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
            let exact = system.discretize(h).unwrap();
            let zero = InputVector::zeros();
            let held = exact.step(&x0, &u, &zero);
            assert!(relative_error(&held, &rk4(&system, &x0, &u, &zero, h)) < 1e-11, "hold, h = {h}");
            let ramp = exact.step(&x0, &u, &slope);
            assert!(relative_error(&ramp, &rk4(&system, &x0, &u, &slope, h)) < 1e-11, "ramp, h = {h}");
        }
    }
}
