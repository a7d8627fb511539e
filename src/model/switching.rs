//! The switching functions of docs/model.md ("Where the mode changes"): per side the tyre's linear
//! load F_lin, its compression δ_t and the stop margins σ_j, σ_r, each affine in the state and the
//! inputs, and which of them a mode watches.

use super::mode::{Level, Mode, Side, SideLevels, Stop, Tyre};
use super::params::Parameters;
use super::state_space::{InputChannel, InputVector, StateSpace, StateVector};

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

/// The eight functions of one parameter set, evaluated as docs/model.md writes them: each has a
/// few terms (a dense row over x and u would be mostly zeros, and they are evaluated at every
/// step).
#[derive(Clone, Debug, PartialEq)]
pub struct SwitchingFunctions {
    k_t: f64,
    c_t: f64,
    /// The lever arms of the tyres and of the springs, b and d.
    b: f64,
    d: f64,
    static_load: f64,
    clearance_jounce: f64,
    clearance_rebound: f64,
}

/// The quantities of one side the functions are made of, at one instant.
struct SideGeometry {
    /// z_0 − (z_a ± bθ_a): the road over the tyre's contact point, and its rate.
    road_over_contact: (f64, f64),
    /// ż_0 − (ż_a ± bθ̇_a) and its rate, for the tyre's damping.
    road_rate_over_contact: (f64, f64),
    /// δ = z_v ± dθ_v − z_a ∓ dθ_a, the suspension's deflection, and its rate.
    deflection: (f64, f64),
}

impl SwitchingFunctions {
    pub fn new(p: &Parameters) -> Self {
        Self {
            k_t: p.k_t,
            c_t: p.c_t,
            b: p.b,
            d: p.d,
            static_load: p.static_tyre_load(),
            clearance_jounce: p.clearance_jounce,
            clearance_rebound: p.clearance_rebound,
        }
    }

    /// The tyres' linear loads F_lin at state `x` and inputs `u`, alone: the study's linear model
    /// checks them at every step.
    #[inline]
    pub fn loads(&self, x: &StateVector, u: &InputVector) -> [f64; 2] {
        let load = |side: Side, sign: f64| {
            let (road, road_rate) = (InputChannel::road(side) as usize, InputChannel::road_rate(side) as usize);
            let (over, rate_over) = (u[road] - x[2] - sign * self.b * x[3], u[road_rate] - x[6] - sign * self.b * x[7]);
            self.static_load + self.k_t * over + self.c_t * rate_over
        };
        [load(Side::Left, 1.0), load(Side::Right, -1.0)]
    }

    /// Every function's value at state `x` and inputs `u`.
    #[inline]
    pub fn values(&self, x: &StateVector, u: &InputVector) -> [f64; FUNCTIONS] {
        self.evaluate(x, u, None).0
    }

    /// Every function's value and rate at (x, u) with input rates `du`, the mode's `system` giving
    /// the accelerations (only the tyres' damping needs them).
    #[inline]
    pub fn levels(
        &self,
        system: &StateSpace,
        x: &StateVector,
        u: &InputVector,
        du: &InputVector,
    ) -> ([f64; FUNCTIONS], [f64; FUNCTIONS]) {
        self.evaluate(x, u, Some((system, du)))
    }

    /// The values, and with `rates_from` the rates.
    #[inline(always)]
    fn evaluate(
        &self,
        x: &StateVector,
        u: &InputVector,
        rates_from: Option<(&StateSpace, &InputVector)>,
    ) -> ([f64; FUNCTIONS], [f64; FUNCTIONS]) {
        let accelerations = match rates_from {
            Some((system, _)) if self.c_t != 0.0 => system.accelerations(x, u),
            _ => nalgebra::Vector4::zeros(),
        };
        let du = rates_from.map_or(InputVector::zeros(), |(_, du)| *du);
        let (mut values, mut rates) = ([0.0; FUNCTIONS], [0.0; FUNCTIONS]);
        for side in Side::BOTH {
            let sign = [1.0, -1.0][side as usize];
            let (road, road_rate) = (InputChannel::road(side) as usize, InputChannel::road_rate(side) as usize);
            let contact = |q: [f64; 4]| q[2] + sign * self.b * q[3];
            let deflect = |q: [f64; 4]| q[0] + sign * self.d * q[1] - q[2] - sign * self.d * q[3];
            let [positions, velocities] = [[x[0], x[1], x[2], x[3]], [x[4], x[5], x[6], x[7]]];
            let acceleration = [accelerations[0], accelerations[1], accelerations[2], accelerations[3]];
            let geometry = SideGeometry {
                road_over_contact: (u[road] - contact(positions), du[road] - contact(velocities)),
                road_rate_over_contact: (u[road_rate] - contact(velocities), du[road_rate] - contact(acceleration)),
                deflection: (deflect(positions), deflect(velocities)),
            };
            let mut put = |function: Function, (value, rate): (f64, f64)| {
                values[function.index()] = value;
                rates[function.index()] = rate;
            };
            // F_lin = F_s + k_t (z_0 − H q) + c_t (ż_0 − H q̇)
            let (over, over_rate) = geometry.road_over_contact;
            let (rate_over, rate_over_rate) = geometry.road_rate_over_contact;
            let load = (
                self.static_load + self.k_t * over + self.c_t * rate_over,
                self.k_t * over_rate + self.c_t * rate_over_rate,
            );
            put(Function::Load(side), load);
            // δ_t = F_s/k_t + z_0 − H q; without tyre damping F_lin = k_t δ_t, computed as such so
            // that the two never disagree in sign by rounding (a wheel would chatter at a switch).
            let compression = if self.c_t == 0.0 {
                (load.0 / self.k_t, load.1 / self.k_t)
            } else {
                (self.static_load / self.k_t + over, over_rate)
            };
            put(Function::Compression(side), compression);
            // σ_j = δ + s_j, σ_r = s_r − δ
            let (deflection, deflection_rate) = geometry.deflection;
            put(Function::JounceMargin(side), (deflection + self.clearance_jounce, deflection_rate));
            put(Function::ReboundMargin(side), (self.clearance_rebound - deflection, -deflection_rate));
        }
        (values, rates)
    }

    /// One function's value and rate.
    pub fn level(
        &self,
        function: usize,
        system: &StateSpace,
        x: &StateVector,
        u: &InputVector,
        du: &InputVector,
    ) -> Level {
        let (values, rates) = self.levels(system, x, u, du);
        Level { value: values[function], rate: rates[function] }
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
        let (values, rates) = self.levels(system, x, u, du);
        let level = |function: Function| Level { value: values[function.index()], rate: rates[function.index()] };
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
}

/// The first instant in [0, 1] (as a fraction of an interval) at which the cubic Hermite
/// interpolant of a function with values `g0`, `g1` ≥ 0 and slopes `m0`, `m1` (per unit fraction)
/// dips below zero, if it does: the interval's end points alone would miss a dip in between.
#[inline]
pub fn hermite_dip(g0: f64, g1: f64, m0: f64, m1: f64) -> Option<f64> {
    // The basis functions of the slopes stay within ±4/27 on [0, 1] and those of the values sum to
    // 1, so H ≥ min(g0, g1) − 4/27·(|m0| + |m1|): almost every step is cleared by that alone.
    if g0.min(g1) > (4.0 / 27.0) * (m0.abs() + m1.abs()) {
        return None;
    }
    hermite_dip_located(g0, g1, m0, m1)
}

#[cold]
#[inline(never)]
fn hermite_dip_located(g0: f64, g1: f64, m0: f64, m1: f64) -> Option<f64> {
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
            let got = f.values(&x, &u)[function.index()];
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
        // Far from zero for its slopes: cleared by the bound, which holds for every cubic.
        assert_eq!(hermite_dip(1.0, 1.0, -2.0, 2.0), None, "1 > 4/27·4: cleared by the bound");
        let lowest = (0..=1000).map(|i| i as f64 / 1000.0).map(|s| {
            let (h00, h10, h01, h11) = (
                2.0 * s * s * s - 3.0 * s * s + 1.0,
                s * s * s - 2.0 * s * s + s,
                -2.0 * s * s * s + 3.0 * s * s,
                s * s * s - s * s,
            );
            h00 + h10 * -2.0 + h01 + h11 * 2.0
        });
        assert!(lowest.fold(f64::INFINITY, f64::min) > 0.0);
    }
}
