//! The study's linear system as the model hands it out (`StateSpace::write_row_major`, the FMI 3.0
//! calculated parameters A, B, C, D, y0) and its natural modes (`StateSpace::natural_modes`,
//! omega_n and zeta), against references written from docs/model.md and never from src/model:
//!
//! - A, B, C, D: the scalar equations and output definitions typed in term by term
//!   (tests/common/physics.rs); y0: the static tyre loads of "Tyre lift-off".
//! - Modes: for a symmetric vehicle heave and roll decouple into two 2-DOF systems (docs, "The
//!   scalar equations"). Undamped, det(K − ω²M) = 0 is a quadratic in ω² with closed-form roots;
//!   damped, det(λ²M + λC + K) = 0 is a quartic, solved here by the Durand–Kerner iteration; with
//!   damping proportional to stiffness (c/k = c_t/k_t = β) each mode is the textbook 1-DOF
//!   oscillator q̈ + βω² q̇ + ω² q = 0, so ω_n is the undamped ω and ζ = βω/2.

mod common;

use std::f64::consts::PI;

use common::physics::Physics;
use halfvehicleroll::model::{NaturalModes, Parameters, StateSpace, SystemArray, MODES, SIGNALS};
use nalgebra::Complex;
use proptest::prelude::*;

type C64 = Complex<f64>;

/// The model's parameters for `physics`, with gravity `g` (the contact parameters at their
/// defaults: the study's mode does not depend on them).
fn parameters(physics: &Physics, g: f64) -> Parameters {
    let Physics { m_v, i_vx, m_a, i_ax, k, c, k_t, c_t, d, b } = *physics;
    Parameters { m_v, i_vx, m_a, i_ax, k, c, k_t, c_t, d, b, g, ..Parameters::default() }
}

/// The rows of [C | D] in the order of the signals (docs/model.md, "Performance characteristics
/// and outputs"; the brief's y order), by the reference's output names; f2l, f2r and f3 are the
/// magnitudes of z_a − z_0l, z_a − z_0r and z_v − z_a, whose rows these signals are. F_z = F_s +
/// F_t has F_t's row; F_stop is 0 with no stop touched.
const SIGNAL_ROWS: [Option<&str>; SIGNALS] = [
    Some("zv"),
    Some("theta_v"),
    Some("za"),
    Some("theta_a"),
    Some("zv_dot"),
    Some("theta_v_dot"),
    Some("za_dot"),
    Some("theta_a_dot"),
    Some("zv_ddot"),
    Some("theta_v_ddot"),
    Some("za_ddot"),
    Some("theta_a_ddot"),
    Some("f2l"),
    Some("f2r"),
    Some("f3"),
    Some("spring_defl_l"),
    Some("spring_defl_r"),
    Some("Fs_l"),
    Some("Fs_r"),
    Some("Ft_l"),
    Some("Ft_r"),
    Some("Ft_l"),
    Some("Ft_r"),
    None,
    None,
];

/// Where F_z,l and F_z,r are in y.
const TYRE_LOADS: [usize; 2] = [21, 22];

/// The reference's arrays, row-major: A, B, C, D, y0.
fn expected_arrays(physics: &Physics, g: f64) -> [Vec<f64>; 5] {
    let derivatives: Vec<_> = (0..8).map(|i| physics.derivative_row(i)).collect();
    let signals: Vec<_> =
        SIGNAL_ROWS.iter().map(|name| name.map_or(([0.0; 8], [0.0; 6]), |n| physics.output(n).row)).collect();
    // docs/model.md, "Tyre lift-off": F_s = (m_v + m_a)·g/2 per tyre.
    let static_load = (physics.m_v + physics.m_a) * g / 2.0;
    let mut y0 = vec![0.0; SIGNALS];
    for i in TYRE_LOADS {
        y0[i] = static_load;
    }
    [
        derivatives.iter().flat_map(|r| r.0).collect(),
        derivatives.iter().flat_map(|r| r.1).collect(),
        signals.iter().flat_map(|r| r.0).collect(),
        signals.iter().flat_map(|r| r.1).collect(),
        y0,
    ]
}

/// Each array of the model's study mode equals the reference's, entry by entry, to rounding
/// relative to the largest entry of its row (the terms an entry is summed from are of that size).
fn assert_arrays_match(physics: &Physics, g: f64) {
    let system = StateSpace::new(&parameters(physics, g));
    for (array, expected) in SystemArray::ALL.into_iter().zip(expected_arrays(physics, g)) {
        let mut got = vec![f64::NAN; array.entries()];
        system.write_row_major(array, &mut got);
        let columns = array.shape().1;
        for (row, (got, expected)) in got.chunks(columns).zip(expected.chunks(columns)).enumerate() {
            let scale = expected.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for (column, (value, e)) in got.iter().zip(expected).enumerate() {
                assert!(
                    (value - e).abs() <= 1e-13 * scale,
                    "{array:?}[{row}][{column}] = {value:e}, the scalar equations give {e:e} ({physics:?}, g = {g})"
                );
            }
        }
    }
}

#[test]
fn the_arrays_at_the_defaults_are_the_scalar_equations() {
    assert_eq!(parameters(&Physics::study(), 9.81), Parameters::default(), "the reference's defaults are the model's");
    assert_arrays_match(&Physics::study(), 9.81);
    assert_arrays_match(&Physics { c_t: 300.0, ..Physics::study() }, 9.81);
}

// ------------------------------------------------------------------------------------------------
// The 2-DOF blocks (docs/model.md, "The scalar equations")
// ------------------------------------------------------------------------------------------------

/// A 2-DOF system m₁ẍ₁ = −k₁(x₁ − x₂) − c₁(ẋ₁ − ẋ₂), m₂ẍ₂ = k₁(x₁ − x₂) + c₁(ẋ₁ − ẋ₂) − k₂x₂ − c₂ẋ₂:
/// body over axle over road, in heave or in roll.
#[derive(Clone, Copy, Debug)]
struct TwoDof {
    m: [f64; 2],
    k: [f64; 2],
    c: [f64; 2],
}

/// One mode of a block: ω_n, ζ and its shape (body, axle), complex for a complex eigenvalue.
#[derive(Clone, Copy, Debug)]
struct BlockMode {
    omega_n: f64,
    zeta: f64,
    shape: [C64; 2],
}

impl BlockMode {
    fn body_dominated(&self) -> bool {
        self.shape[0].norm() > self.shape[1].norm()
    }
}

/// The heave block: z_v over z_a, two springs and two dampers, two tyres.
fn heave(p: &Physics) -> TwoDof {
    TwoDof { m: [p.m_v, p.m_a], k: [2.0 * p.k, 2.0 * p.k_t], c: [2.0 * p.c, 2.0 * p.c_t] }
}

/// The roll block: θ_v over θ_a, the springs at lever arm d, the tyres at b.
fn roll(p: &Physics) -> TwoDof {
    let (d2, b2) = (p.d * p.d, p.b * p.b);
    TwoDof { m: [p.i_vx, p.i_ax], k: [2.0 * p.k * d2, 2.0 * p.k_t * b2], c: [2.0 * p.c * d2, 2.0 * p.c_t * b2] }
}

impl TwoDof {
    /// The undamped ω of det(K − ω²M) = 0:
    /// m₁m₂ ω⁴ − (m₁(k₁ + k₂) + m₂k₁) ω² + k₁k₂ = 0, ascending.
    fn undamped(&self) -> [f64; 2] {
        let ([m1, m2], [k1, k2]) = (self.m, self.k);
        let (a, b, c) = (m1 * m2, m1 * (k1 + k2) + m2 * k1, k1 * k2);
        // b² − 4ac = (m₁(k₁+k₂) − m₂k₁)² + 4m₁m₂k₁² > 0; the small root without cancellation.
        let root = b + (b * b - 4.0 * a * c).sqrt();
        [(2.0 * c / root).sqrt(), (root / (2.0 * a)).sqrt()]
    }

    /// λ²M + λC + K.
    fn dynamic_stiffness(&self, lambda: C64) -> [[C64; 2]; 2] {
        let ([m1, m2], [k1, k2], [c1, c2]) = (self.m, self.k, self.c);
        let l2 = lambda * lambda;
        [
            [l2 * m1 + lambda * c1 + k1, -(lambda * c1 + k1)],
            [-(lambda * c1 + k1), l2 * m2 + lambda * (c1 + c2) + (k1 + k2)],
        ]
    }

    /// det(λ²M + λC + K) = (m₁λ² + c₁λ + k₁)(m₂λ² + (c₁+c₂)λ + k₁+k₂) − (c₁λ + k₁)², coefficients
    /// of λ⁰ … λ⁴.
    fn characteristic_polynomial(&self) -> [f64; 5] {
        let ([m1, m2], [k1, k2], [c1, c2]) = (self.m, self.k, self.c);
        let (p, q, r) = ([k1, c1, m1], [k1 + k2, c1 + c2, m2], [k1, c1]);
        let mut coefficients = [0.0; 5];
        for i in 0..3 {
            for j in 0..3 {
                coefficients[i + j] += p[i] * q[j];
            }
        }
        for i in 0..2 {
            for j in 0..2 {
                coefficients[i + j] -= r[i] * r[j];
            }
        }
        coefficients
    }

    /// The mode shape of an eigenvalue: the null vector (Q₁₂, −Q₁₁) of the first row of
    /// λ²M + λC + K (Q₁₂ = −(c₁λ + k₁) and Q₁₁ are never both 0 for λ ≠ 0), unit length.
    fn shape(&self, lambda: C64) -> [C64; 2] {
        let q = self.dynamic_stiffness(lambda);
        let shape = [q[0][1], -q[0][0]];
        let norm = (shape[0].norm_sqr() + shape[1].norm_sqr()).sqrt();
        shape.map(|s| s / norm)
    }

    /// Both modes, ascending: the quartic's roots, a complex pair as one mode, real roots paired
    /// by their shapes (docs/model.md, "Natural modes": the pairing with the most nearly parallel
    /// shapes).
    fn modes(&self) -> [BlockMode; 2] {
        let roots = quartic_roots(self.characteristic_polynomial());
        let mut modes = Vec::new();
        let mut reals = Vec::new();
        for root in roots {
            // Durand–Kerner leaves real roots with an imaginary part of rounding size.
            if root.im.abs() <= 1e-9 * root.norm() {
                reals.push(root.re);
            } else if root.im > 0.0 {
                let omega_n = root.norm();
                modes.push(BlockMode { omega_n, zeta: -root.re / omega_n, shape: self.shape(root) });
            }
        }
        let pairs = match reals.len() {
            0 => vec![],
            2 => vec![(0, 1)],
            4 => {
                let cosine = |i: usize, j: usize| {
                    let (a, b) = (self.shape(reals[i].into()), self.shape(reals[j].into()));
                    (a[0] * b[0] + a[1] * b[1]).norm()
                };
                let pairings = [[(0, 1), (2, 3)], [(0, 2), (1, 3)], [(0, 3), (1, 2)]];
                let score = |pairing: &[(usize, usize); 2]| pairing.iter().map(|&(i, j)| cosine(i, j)).sum::<f64>();
                pairings.into_iter().max_by(|a, b| score(a).total_cmp(&score(b))).unwrap().to_vec()
            }
            n => panic!("{n} real roots of {self:?}"),
        };
        for (i, j) in pairs {
            let (l1, l2) = (reals[i], reals[j]);
            let omega_n = (l1 * l2).sqrt();
            modes.push(BlockMode { omega_n, zeta: -(l1 + l2) / (2.0 * omega_n), shape: self.shape(l1.into()) });
        }
        assert_eq!(modes.len(), 2, "roots {roots:?} of {self:?}");
        modes.sort_by(|a, b| a.omega_n.total_cmp(&b.omega_n));
        [modes[0], modes[1]]
    }
}

/// The roots of Σ p_i λ^i (p₄ ≠ 0) by the Durand–Kerner (Weierstrass) iteration: all four at
/// once, each moved by p(z_i)/(p₄ Π_(j≠i) (z_i − z_j)), from the customary (0.4 + 0.9i)^k spread
/// over Fujiwara's bound on the roots' size. Checked by their residuals.
fn quartic_roots(p: [f64; 5]) -> [C64; 4] {
    let monic = p.map(|c| c / p[4]);
    let value = |z: C64| monic.iter().rev().fold(C64::new(0.0, 0.0), |sum, &c| sum * z + c);
    let bound = (1..=4).map(|k| monic[4 - k].abs().powf(1.0 / k as f64)).fold(0.0, f64::max) * 2.0;
    let mut z: [C64; 4] = std::array::from_fn(|k| C64::new(0.4, 0.9).powu(k as u32 + 1) * bound);
    for _ in 0..10_000 {
        let mut largest_move = 0.0_f64;
        for i in 0..4 {
            let others = (0..4).filter(|&j| j != i).fold(C64::new(1.0, 0.0), |product, j| product * (z[i] - z[j]));
            let step = value(z[i]) / others;
            z[i] -= step;
            largest_move = largest_move.max(step.norm() / z[i].norm());
        }
        if largest_move < 1e-15 {
            break;
        }
    }
    for root in z {
        // Relative to the size of the terms summed, |p_i||z|^i.
        let size = monic.iter().rev().fold(0.0, |sum, c| sum * root.norm() + c.abs());
        assert!(value(root).norm() <= 1e-11 * size, "root {root} of {p:?}: residual {}", value(root).norm());
    }
    z
}

/// Both blocks' modes, sorted by ω_n as the model sorts them, each with whether it is heave.
fn reference_modes(p: &Physics) -> [(BlockMode, bool); MODES] {
    let mut all: Vec<_> =
        heave(p).modes().map(|m| (m, true)).into_iter().chain(roll(p).modes().map(|m| (m, false))).collect();
    all.sort_by(|a, b| a.0.omega_n.total_cmp(&b.0.omega_n));
    [all[0], all[1], all[2], all[3]]
}

fn modes_of(p: &Physics) -> NaturalModes {
    StateSpace::new(&parameters(p, 9.81)).natural_modes().unwrap_or_else(|e| panic!("{p:?}: {e}"))
}

/// ω_n to `relative`, ζ to `relative` of max(ζ, 1) (a ζ far above 1 is a ratio of large numbers).
fn assert_modes(got: &NaturalModes, omega_n: [f64; MODES], zeta: [f64; MODES], relative: f64, context: &str) {
    for i in 0..MODES {
        assert!(
            (got.omega_n[i] - omega_n[i]).abs() <= relative * omega_n[i],
            "mode {i}: omega_n {:?} against {omega_n:?} ({context})",
            got.omega_n
        );
        assert!(
            (got.zeta[i] - zeta[i]).abs() <= relative * zeta[i].abs().max(1.0),
            "mode {i}: zeta {:?} against {zeta:?} ({context})",
            got.zeta
        );
    }
}

/// The undamped frequencies of both blocks, ascending.
fn undamped(p: &Physics) -> [f64; MODES] {
    let mut all = [heave(p).undamped(), roll(p).undamped()].concat();
    all.sort_by(f64::total_cmp);
    [all[0], all[1], all[2], all[3]]
}

#[test]
fn undamped_the_frequencies_are_the_roots_of_det_k_minus_omega_squared_m() {
    let p = Physics { c: 0.0, c_t: 0.0, ..Physics::study() };
    let frequencies = undamped(&p);
    assert_modes(&modes_of(&p), frequencies, [0.0; MODES], 1e-12, "study, undamped");
    // docs/model.md, "The scalar equations": about 0.86 Hz (body roll), 1.0 Hz (body bounce),
    // 7.5 Hz (axle hop) and 11.7 Hz (axle tramp), in that order.
    let hz = frequencies.map(|w| w / (2.0 * PI));
    for (got, (documented, digits)) in hz.iter().zip([(0.86, 0.005), (1.0, 0.05), (7.5, 0.05), (11.7, 0.05)]) {
        assert!((got - documented).abs() <= digits, "{hz:?} Hz");
    }
}

/// The study's modes, identified by their shapes (the block says heave or roll, the larger
/// amplitude body or axle), in docs/model.md's order with its values.
#[test]
fn the_studys_modes_are_body_roll_body_bounce_axle_hop_axle_tramp() {
    let p = Physics::study();
    let reference = reference_modes(&p);
    let names: Vec<&str> = reference
        .iter()
        .map(|(mode, is_heave)| match (is_heave, mode.body_dominated()) {
            (true, true) => "body bounce",
            (false, true) => "body roll",
            (true, false) => "axle hop",
            (false, false) => "axle tramp",
        })
        .collect();
    assert_eq!(names, ["body roll", "body bounce", "axle hop", "axle tramp"]);
    let got = modes_of(&p);
    assert_modes(&got, reference.map(|m| m.0.omega_n), reference.map(|m| m.0.zeta), 1e-12, "study");
    // docs/model.md, "Natural modes": the table's values to its digits (ω_n, f, ζ, undamped f).
    let table = [
        (5.504, 0.876, 0.256, 0.863),
        (6.631, 1.055, 0.260, 1.011),
        (45.05, 7.171, 0.567, 7.481),
        (72.67, 11.57, 0.388, 11.74),
    ];
    let undamped_hz = undamped(&Physics { c: 0.0, ..p }).map(|w| w / (2.0 * PI));
    for (i, (omega_n, hz, zeta, undamped)) in table.into_iter().enumerate() {
        let close = |got: f64, documented: f64| (got - documented).abs() <= 1e-3 * documented;
        assert!(close(got.omega_n[i], omega_n) && close(got.omega_n[i] / (2.0 * PI), hz), "{got:?}");
        assert!((got.zeta[i] - zeta).abs() <= 6e-4, "{got:?}");
        assert!(close(undamped_hz[i], undamped), "{undamped_hz:?} Hz");
    }
}

/// Damping proportional to stiffness, c/k = c_t/k_t = β: C = βK, the undamped mode shapes
/// diagonalise both, and each mode is q̈ + βω²q̇ + ω²q = 0: ω_n = ω, ζ = βω/2, overdamped
/// (two real eigenvalues of one shape) where βω > 2. With β = 0.5 all four are.
#[test]
fn proportional_damping_gives_the_textbook_damping_ratios() {
    for beta in [1e-4, 0.002, 0.02, 0.1, 0.5, 3.0] {
        let study = Physics::study();
        let p = Physics { c: beta * study.k, c_t: beta * study.k_t, ..study };
        let omega = undamped(&p);
        assert_modes(&modes_of(&p), omega, omega.map(|w| beta * w / 2.0), 1e-9, &format!("beta = {beta}"));
    }
}

#[test]
fn damped_modes_are_the_roots_of_the_characteristic_polynomials() {
    for p in [Physics::study(), Physics { c_t: 300.0, ..Physics::study() }, Physics { c: 40_000.0, ..Physics::study() }]
    {
        let reference = reference_modes(&p);
        assert_modes(&modes_of(&p), reference.map(|m| m.0.omega_n), reference.map(|m| m.0.zeta), 1e-9, "");
    }
}

/// Each parameter of the study's table from a tenth to ten times its value (dampings from 0, the
/// tyre's to 20 kN·s/m), log-uniform.
fn physics() -> impl Strategy<Value = Physics> {
    let study = Physics::study().values();
    let scale = prop::array::uniform10(-1.0..1.0f64);
    let tyre_damping = prop_oneof![Just(0.0), 0.0..20_000.0f64];
    let suspension_damping = prop_oneof![Just(0.0), 0.0..57_000.0f64];
    (scale, suspension_damping, tyre_damping).prop_map(move |(scale, c, c_t)| {
        let mut values: [f64; 10] = std::array::from_fn(|i| study[i] * 10f64.powf(scale[i]));
        (values[5], values[7]) = (c, c_t);
        Physics::from_values(values)
    })
}

proptest! {
    #[test]
    fn random_arrays_are_the_scalar_equations(p in physics(), g in 0.0..20.0f64) {
        assert_arrays_match(&p, g);
    }

    #[test]
    fn random_modes_are_the_roots_of_the_characteristic_polynomials(p in physics()) {
        let reference = reference_modes(&p);
        assert_modes(&modes_of(&p), reference.map(|m| m.0.omega_n), reference.map(|m| m.0.zeta), 1e-8, &format!("{p:?}"));
    }

    #[test]
    fn random_undamped_modes_have_the_closed_form_frequencies(p in physics()) {
        let p = Physics { c: 0.0, c_t: 0.0, ..p };
        assert_modes(&modes_of(&p), undamped(&p), [0.0; MODES], 1e-10, &format!("{p:?}"));
    }
}
