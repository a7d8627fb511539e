//! The switching functions of docs/model.md ("Where the mode changes"): per side the tyre's linear
//! load F_lin, its compression δ_t and the stop margins σ_j, σ_r, each affine in the state and the
//! inputs, and which of them a mode watches.

use nalgebra::SMatrix;

use super::mode::{Level, Mode, Side, SideLevels, Stop, Tyre};
use super::params::Parameters;
use super::state_space::{Geometry, InputChannel, InputVector, StateSpace, StateVector, INPUTS, STATES};

/// Four functions per side.
pub const FUNCTIONS: usize = 8;

/// A switching function: what, and on which side (its index is `kind * 2 + side`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Function {
    Load(Side),
    Compression(Side),
    JounceMargin(Side),
    ReboundMargin(Side),
}

impl Function {
    pub fn index(self) -> usize {
        let (kind, side) = match self {
            Self::Load(side) => (0, side),
            Self::Compression(side) => (1, side),
            Self::JounceMargin(side) => (2, side),
            Self::ReboundMargin(side) => (3, side),
        };
        kind * 2 + side as usize
    }
}

/// The eight functions of one parameter set, as f = c·x + d·u + k, stored by column so that each
/// function's coefficients are contiguous.
#[derive(Clone, Debug, PartialEq)]
pub struct SwitchingFunctions {
    states: SMatrix<f64, STATES, FUNCTIONS>,
    inputs: SMatrix<f64, INPUTS, FUNCTIONS>,
    constants: [f64; FUNCTIONS],
    /// Whether a function depends on the rates in x (only the load, with c_t > 0): its own rate
    /// then needs the accelerations.
    on_rates: [bool; FUNCTIONS],
    /// Without tyre damping the load is k_t·δ_t: the compression is then computed as the load over
    /// k_t, so that the two never disagree in sign by rounding (a wheel would chatter at a switch).
    compression_as_load: Option<f64>,
}

impl SwitchingFunctions {
    pub fn new(p: &Parameters) -> Self {
        let geometry = Geometry::new(p);
        let mut functions = Self {
            states: SMatrix::zeros(),
            inputs: SMatrix::zeros(),
            constants: [0.0; FUNCTIONS],
            on_rates: [false; FUNCTIONS],
            compression_as_load: (p.c_t == 0.0).then_some(p.k_t),
        };
        let static_load = p.static_tyre_load();
        for side in Side::BOTH {
            let (tyre, spring) = (geometry.tyre[side as usize], geometry.spring[side as usize]);
            let (road, road_rate) = (InputChannel::road(side), InputChannel::road_rate(side));
            // F_lin = F_s + k_t (z_0 − H q) + c_t (ż_0 − H q̇)
            let load = Function::Load(side).index();
            for j in 0..4 {
                functions.states[(j, load)] = -p.k_t * tyre[j];
                functions.states[(j + 4, load)] = -p.c_t * tyre[j];
            }
            functions.inputs[(road as usize, load)] = p.k_t;
            functions.inputs[(road_rate as usize, load)] = p.c_t;
            functions.constants[load] = static_load;
            functions.on_rates[load] = p.c_t != 0.0;
            // δ_t = F_s/k_t + z_0 − H q
            let compression = Function::Compression(side).index();
            for j in 0..4 {
                functions.states[(j, compression)] = -tyre[j];
            }
            functions.inputs[(road as usize, compression)] = 1.0;
            functions.constants[compression] = static_load / p.k_t;
            // σ_j = G q + s_j, σ_r = s_r − G q
            let (jounce, rebound) = (Function::JounceMargin(side).index(), Function::ReboundMargin(side).index());
            for j in 0..4 {
                functions.states[(j, jounce)] = spring[j];
                functions.states[(j, rebound)] = -spring[j];
            }
            functions.constants[jounce] = p.clearance_jounce;
            functions.constants[rebound] = p.clearance_rebound;
        }
        functions
    }

    /// The value of `function` at state `x` and inputs `u`.
    #[inline]
    pub fn value(&self, function: usize, x: &StateVector, u: &InputVector) -> f64 {
        if let Some((load, k_t)) = self.as_load(function) {
            return self.value(load, x, u) / k_t;
        }
        self.states.column(function).dot(x) + self.inputs.column(function).dot(u) + self.constants[function]
    }

    /// The load function of the same side, and k_t, when a compression is computed from it.
    fn as_load(&self, function: usize) -> Option<(usize, f64)> {
        let is_compression = (2..4).contains(&function);
        self.compression_as_load.filter(|_| is_compression).map(|k_t| (function - 2, k_t))
    }

    /// Its value and rate at (x, u) with input rates `du`, the mode's `system` giving ẋ.
    #[inline]
    pub fn level(
        &self,
        function: usize,
        system: &StateSpace,
        x: &StateVector,
        u: &InputVector,
        du: &InputVector,
    ) -> Level {
        if let Some((load, k_t)) = self.as_load(function) {
            let Level { value, rate } = self.level(load, system, x, u, du);
            return Level { value: value / k_t, rate: rate / k_t };
        }
        let c = self.states.column(function);
        // ẋ's first half is the velocities; the accelerations only when the function needs them.
        let mut rate = c.fixed_rows::<4>(0).dot(&x.fixed_rows::<4>(4)) + self.inputs.column(function).dot(du);
        if self.on_rates[function] {
            rate += c.fixed_rows::<4>(4).dot(&system.accelerations(x, u));
        }
        Level { value: self.value(function, x, u), rate }
    }

    /// Every function of `side`, for the rules of the mode.
    pub fn side_levels(
        &self,
        side: Side,
        system: &StateSpace,
        x: &StateVector,
        u: &InputVector,
        du: &InputVector,
    ) -> SideLevels {
        let level = |function: Function| self.level(function.index(), system, x, u, du);
        SideLevels {
            load: level(Function::Load(side)),
            compression: level(Function::Compression(side)),
            jounce_margin: level(Function::JounceMargin(side)),
            rebound_margin: level(Function::ReboundMargin(side)),
        }
    }
}

/// A function a mode watches, with the sign that makes it ≥ 0 while the mode holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Watched {
    pub function: usize,
    pub sign: f64,
}

/// What a mode watches: at most two functions per side for the tyre and two for the stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WatchList {
    entries: [Watched; FUNCTIONS],
    len: usize,
}

impl WatchList {
    /// The functions whose sign change ends `mode` (docs/model.md's "leaves when" columns). With
    /// the linear tyre (`lift_off` false) a tyre's load is watched only until its side's crossing
    /// below zero has been `reported`; without stops their margins are not watched.
    pub fn of(mode: &Mode, lift_off: bool, stops: bool, reported: [bool; 2]) -> Self {
        let mut list = Self { entries: [Watched { function: 0, sign: 1.0 }; FUNCTIONS], len: 0 };
        let mut watch = |function: Function, sign: f64| {
            list.entries[list.len] = Watched { function: function.index(), sign };
            list.len += 1;
        };
        for side in Side::BOTH {
            let state = mode.side(side);
            match (lift_off, state.tyre) {
                (false, _) if reported[side as usize] => {}
                (false, _) | (true, Tyre::Contact) => watch(Function::Load(side), 1.0),
                (true, Tyre::Air) => watch(Function::Compression(side), -1.0),
                (true, Tyre::Separating) => {
                    watch(Function::Compression(side), 1.0);
                    watch(Function::Load(side), -1.0);
                }
            }
            match (stops, state.stop) {
                (false, _) => {}
                (true, Stop::Free) => {
                    watch(Function::JounceMargin(side), 1.0);
                    watch(Function::ReboundMargin(side), 1.0);
                }
                (true, Stop::Jounce) => watch(Function::JounceMargin(side), -1.0),
                (true, Stop::Rebound) => watch(Function::ReboundMargin(side), -1.0),
            }
        }
        list
    }

    pub fn as_slice(&self) -> &[Watched] {
        &self.entries[..self.len]
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// The first instant in [0, 1] (as a fraction of an interval) at which the cubic Hermite
/// interpolant of a function with values `g0`, `g1` ≥ 0 and slopes `m0`, `m1` (per unit fraction)
/// dips below zero, if it does: the interval's end points alone would miss a dip in between.
pub fn hermite_dip(g0: f64, g1: f64, m0: f64, m1: f64) -> Option<f64> {
    // H(s) = a s³ + b s² + m0 s + g0.
    let a = 2.0 * g0 + m0 - 2.0 * g1 + m1;
    let b = -3.0 * g0 - 2.0 * m0 + 3.0 * g1 - m1;
    let cubic = |s: f64| ((a * s + b) * s + m0) * s + g0;
    // H'(s) = 3a s² + 2b s + m0 = 0.
    let (qa, qb, qc) = (3.0 * a, 2.0 * b, m0);
    // The roots without cancellation: q = −(qb + sign(qb)·√disc)/2, roots q/qa and qc/q.
    let discriminant = qb * qb - 4.0 * qa * qc;
    let critical = if discriminant < 0.0 {
        [f64::NAN; 2]
    } else {
        let q = -0.5 * (qb + qb.signum() * discriminant.sqrt());
        [q / qa, qc / q]
    };
    critical.into_iter().filter(|s| *s > 0.0 && *s < 1.0 && cubic(*s) < 0.0).min_by(f64::total_cmp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_functions_follow_their_definitions() {
        let p = Parameters {
            c_t: 300.0,
            k_stop: 1e5,
            clearance_jounce: 0.04,
            clearance_rebound: 0.06,
            ..Parameters::default()
        };
        let f = SwitchingFunctions::new(&p);
        let x = StateVector::from_column_slice(&[0.01, -0.02, 0.003, 0.004, 0.1, -0.2, 0.3, -0.4]);
        let u = InputVector::from_column_slice(&[0.02, -0.01, 0.5, -0.7, 300.0, -120.0]);
        let fs = p.static_tyre_load();
        let compression_l = fs / p.k_t + 0.02 - 0.003 - p.b * 0.004;
        let load_r = fs + p.k_t * (-0.01 - 0.003 + p.b * 0.004) + p.c_t * (-0.7 - 0.3 + p.b * -0.4);
        let deflection_l = 0.01 + p.d * -0.02 - 0.003 - p.d * 0.004;
        let expect = [
            (Function::Compression(Side::Left), compression_l),
            (Function::Load(Side::Right), load_r),
            (Function::JounceMargin(Side::Left), deflection_l + 0.04),
            (Function::ReboundMargin(Side::Left), 0.06 - deflection_l),
        ];
        for (function, value) in expect {
            let got = f.value(function.index(), &x, &u);
            assert!((got - value).abs() <= 1e-12 * value.abs().max(1.0), "{function:?}: {got} != {value}");
        }
    }

    #[test]
    fn a_dip_between_positive_end_points_is_found_and_a_hump_is_not() {
        // g(s) = (s − 0.5)² − 0.01: positive at both ends, negative around the middle.
        let dip = hermite_dip(0.24, 0.24, -1.0, 1.0).expect("a dip");
        assert!((dip - 0.5).abs() < 1e-12, "{dip}");
        assert_eq!(hermite_dip(0.24, 0.24, 1.0, -1.0), None, "a hump");
        assert_eq!(hermite_dip(1.0, 2.0, 1.0, 1.0), None, "a line");
        assert_eq!(hermite_dip(0.0, 0.0, 0.0, 0.0), None, "resting at zero");
    }
}
