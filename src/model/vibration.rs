//! The natural modes of a mode's equations (docs/model.md, "Natural modes"): the undamped natural
//! frequency ω_n and damping ratio ζ of each of the four modes, from the eigenvalues of A.
//!
//! For the symmetric vehicle heave and roll decouple: A is two 2-DOF systems, (z_v, z_a, ż_v, ż_a)
//! and (θ_v, θ_a, θ̇_v, θ̇_a), two modes each, whose eigenvalues are computed apart, so that a heave
//! and a roll eigenvalue that happen to (nearly) coincide cannot be mixed up. In each, a complex
//! pair λ, λ̄ is one mode: ω_n = |λ|, ζ = −Re λ/|λ|. Real eigenvalues l₁, l₂ of one mode give
//! ω_n = √(l₁l₂), ζ = −(l₁ + l₂)/(2√(l₁l₂)); when all four of a system's are real, they are
//! paired by their mode shapes, the pairing whose shapes are most nearly parallel (the two
//! eigenvalues of one overdamped mode share its shape exactly under proportional damping, nearly
//! otherwise).

use std::fmt;

use nalgebra::{Complex, Matrix2, Matrix4, Schur, Vector2};

use super::balancing::balancing;
use super::state_space::{StateSpace, STATES};

/// Four degrees of freedom, four modes.
pub const MODES: usize = STATES / 2;

/// Where heave's and roll's states are in x: (z_v, z_a, ż_v, ż_a) and (θ_v, θ_a, θ̇_v, θ̇_a).
const SYSTEMS: [[usize; 4]; 2] = [[0, 2, 4, 6], [1, 3, 5, 7]];

/// The slowest mode, relative to its balanced system matrix's largest entry, told apart from a
/// zero eigenvalue: rounding splits the double zero of a rigid-body motion into a pair of up to
/// √ε (1.5·10⁻⁸) times that entry, 3·10⁻⁹ on the modes with both wheels in the air. Ten times the
/// split's bound. A slower mode loses digits as its ratio r falls (against LAPACK, over random
/// parameters 10¹² apart: at worst 10⁻⁸ relative for r ≥ 10⁻⁴, 10⁻⁴ for r ≥ 10⁻⁶, 4·10⁻³ at the
/// limit).
pub const RESOLUTION: f64 = 1e-7;

/// The Schur iteration's limit: a 4×4 converges in a few dozen sweeps; far more means the
/// iteration cycles (the matrix is not one the model builds), and it would otherwise run forever.
const MAX_SCHUR_ITERATIONS: usize = 1_000;

/// The four modes, by undamped natural frequency ascending.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NaturalModes {
    /// Undamped natural frequencies ω_n [rad/s], ascending.
    pub omega_n: [f64; MODES],
    /// Damping ratios ζ [1], in the same order.
    pub zeta: [f64; MODES],
}

/// Equations without four natural modes. Valid parameters exclude a zero or growing eigenvalue
/// in the study's mode (its stiffness matrix is positive definite, its damping semi-definite);
/// rounding can still produce one when the parameters are many orders of magnitude apart, and a
/// mode with both wheels off the road has rigid-body motions (nothing holds the vehicle).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ModalError {
    /// A has an entry that is not finite, or the modes' values are not (they overflow).
    NotFinite,
    /// Heave and roll are coupled (one wheel off the road, or one suspension on a stop): not a
    /// mode whose natural modes the model computes.
    Coupled,
    /// The eigenvalue iteration did not converge.
    NoConvergence,
    /// A mode of two real eigenvalues that are not both < 0: a zero eigenvalue (a rigid-body
    /// motion) or a growing one, so no natural frequency.
    NotOscillating { eigenvalues: [f64; 2] },
    /// A mode slower than [`RESOLUTION`] times its balanced system matrix's largest entry
    /// `scale`, which the eigenvalues cannot tell from a zero one.
    Unresolved { omega_n: f64, scale: f64 },
}

impl fmt::Display for ModalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotFinite => write!(f, "the natural modes are not finite: the system matrix overflows"),
            Self::Coupled => write!(f, "heave and roll are coupled in this mode: its natural modes are not computed"),
            Self::NoConvergence => write!(f, "the eigenvalues of the system matrix did not converge"),
            Self::NotOscillating { eigenvalues: [l1, l2] } => write!(
                f,
                "a mode has the real eigenvalues {l1:e} and {l2:e} 1/s, not both negative, so no natural frequency: the parameters are many orders of magnitude apart"
            ),
            Self::Unresolved { omega_n, scale } => write!(
                f,
                "a mode of natural frequency {omega_n:e} rad/s is too slow against the system's rates ({scale:e} 1/s) to be told from zero: the parameters are many orders of magnitude apart"
            ),
        }
    }
}

impl std::error::Error for ModalError {}

/// One mode's (ω_n, ζ).
type OmegaZeta = (f64, f64);

impl StateSpace {
    /// The natural modes of ẋ = A x: ω_n and ζ of each, sorted by ω_n. For a mode in which heave
    /// and roll decouple: the study's, and any other symmetric one.
    pub fn natural_modes(&self) -> Result<NaturalModes, ModalError> {
        if !super::all_finite(self.a.as_slice()) {
            return Err(ModalError::NotFinite);
        }
        let [heave, roll] = SYSTEMS;
        let coupled = heave.iter().any(|&i| roll.iter().any(|&j| self.a[(i, j)] != 0.0 || self.a[(j, i)] != 0.0));
        if coupled {
            return Err(ModalError::Coupled);
        }
        let mut modes = [(0.0, 0.0); MODES];
        for (pair, states) in modes.chunks_exact_mut(2).zip(SYSTEMS) {
            pair.copy_from_slice(&two_dof_modes(&Matrix4::from_fn(|i, j| self.a[(states[i], states[j])]))?);
        }
        modes.sort_by(|a, b| a.0.total_cmp(&b.0));
        let result = NaturalModes { omega_n: modes.map(|m| m.0), zeta: modes.map(|m| m.1) };
        if !super::all_finite(&result.omega_n) || !super::all_finite(&result.zeta) {
            return Err(ModalError::NotFinite);
        }
        Ok(result)
    }
}

/// The two modes of one 2-DOF system ẋ = A x, x = (q₁, q₂, q̇₁, q̇₂), from the eigenvalues of A
/// balanced: nalgebra does not balance, and A's entries span the squares of its frequencies
/// (1 above, M⁻¹K below), which costs a slow mode digits (3·10⁻¹⁰ relative for one 6000 times
/// slower than the fastest, with one scale for all rates; 10⁻¹⁵ balanced state by state).
fn two_dof_modes(a: &Matrix4<f64>) -> Result<[OmegaZeta; 2], ModalError> {
    let balanced = balance(*a);
    let scale = balanced.amax();
    let schur = Schur::try_new(balanced, f64::EPSILON, MAX_SCHUR_ITERATIONS).ok_or(ModalError::NoConvergence)?;
    let eigenvalues: [Complex<f64>; 4] = schur.complex_eigenvalues().into();
    // The 2×2 blocks of the real Schur form give a pair λ, λ̄ with exactly opposite imaginary
    // parts; its 1×1 blocks give exactly real eigenvalues.
    let complex = eigenvalues.iter().filter(|l| l.im > 0.0).map(|l| (l.norm(), -l.re / l.norm()));
    let mut real = [0.0; 4];
    let mut real_count = 0;
    for l in eigenvalues.iter().filter(|l| l.im == 0.0) {
        real[real_count] = l.re;
        real_count += 1;
    }
    let pairs: &[(usize, usize)] = match real_count {
        0 => &[],
        2 => &[(0, 1)],
        _ => {
            let shapes = real.map(|l| mode_shape(a, l));
            let cosine = |(i, j): (usize, usize)| shapes[i].dot(&shapes[j]).abs();
            static PAIRINGS: [[(usize, usize); 2]; 3] = [[(0, 1), (2, 3)], [(0, 2), (1, 3)], [(0, 3), (1, 2)]];
            let score = |pairing: &[(usize, usize); 2]| cosine(pairing[0]) + cosine(pairing[1]);
            PAIRINGS.iter().max_by(|x, y| score(x).total_cmp(&score(y))).expect("three pairings")
        }
    };
    let mut modes = [(0.0, 0.0); 2];
    let overdamped = pairs.iter().map(|&(i, j)| {
        let (l1, l2) = (real[i], real[j]);
        if !(l1 < 0.0 && l2 < 0.0) {
            return Err(ModalError::NotOscillating { eigenvalues: [l1, l2] });
        }
        let omega = (l1 * l2).sqrt();
        Ok((omega, -(l1 + l2) / (2.0 * omega)))
    });
    for (mode, value) in modes.iter_mut().zip(complex.map(Ok).chain(overdamped)) {
        *mode = value?;
    }
    for &(omega_n, _) in &modes {
        if omega_n < RESOLUTION * scale {
            return Err(ModalError::Unresolved { omega_n, scale });
        }
    }
    Ok(modes)
}

/// The shape φ (unit length) of a real eigenvalue λ of a 2-DOF system: the eigenvector is
/// (φ, λφ), so φ is the null vector of λ²I − λA_vv − A_vq (A's lower blocks: −M⁻¹C_d, −M⁻¹K),
/// orthogonal to its larger row (rounding leaves the matrix not quite singular).
fn mode_shape(a: &Matrix4<f64>, lambda: f64) -> Vector2<f64> {
    let quadratic =
        Matrix2::identity() * (lambda * lambda) - a.fixed_view::<2, 2>(2, 2) * lambda - a.fixed_view::<2, 2>(2, 0);
    let [first, second] = [quadratic.row(0), quadratic.row(1)];
    let row = if first.norm() >= second.norm() { first } else { second };
    // A zero matrix (every shape a null vector) leaves the pairing arbitrary: any unit vector.
    Vector2::new(row[1], -row[0]).try_normalize(0.0).unwrap_or_else(Vector2::x)
}

/// D⁻¹ A D for the diagonal D of powers of 2 that makes each state's row and column of similar
/// size ([`balancing`], which LAPACK's eigensolvers apply first): a similarity, so the same
/// eigenvalues, and exact, since powers of 2 only shift exponents.
fn balance(a: Matrix4<f64>) -> Matrix4<f64> {
    let d = balancing(&a);
    Matrix4::from_fn(|i, j| a[(i, j)] * d[j] / d[i])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Mode, Parameters, SideMode, Stop, Tyre};

    #[test]
    fn both_wheels_in_the_air_leave_rigid_body_motions() {
        let both_in_air = Mode([SideMode { tyre: Tyre::Air, stop: Stop::Free }; 2]);
        for c_t in [0.0, 1e3] {
            let system = StateSpace::of_mode(&Parameters { c_t, ..Parameters::default() }, both_in_air);
            // Nothing holds the vehicle: heave and roll of the whole have double zero eigenvalues,
            // which rounding splits into a tiny pair, real or complex.
            let modes = system.natural_modes();
            assert!(
                matches!(modes, Err(ModalError::NotOscillating { .. } | ModalError::Unresolved { .. })),
                "{modes:?}"
            );
        }
    }

    #[test]
    fn one_wheel_in_the_air_couples_heave_and_roll() {
        let one =
            Mode([SideMode { tyre: Tyre::Air, stop: Stop::Free }, SideMode { tyre: Tyre::Contact, stop: Stop::Free }]);
        assert_eq!(StateSpace::of_mode(&Parameters::default(), one).natural_modes(), Err(ModalError::Coupled));
        let both_on_stops = Mode([SideMode { tyre: Tyre::Contact, stop: Stop::Jounce }; 2]);
        let stiffer = StateSpace::of_mode(&Parameters { k_stop: 1e6, ..Parameters::default() }, both_on_stops);
        assert!(stiffer.natural_modes().is_ok(), "symmetric: heave and roll stay apart");
    }

    #[test]
    fn non_finite_matrices_are_refused() {
        let mut system = StateSpace::new(&Parameters::default());
        system.a[(5, 1)] = f64::NAN;
        assert_eq!(system.natural_modes(), Err(ModalError::NotFinite));
        system.a[(5, 1)] = f64::INFINITY;
        assert_eq!(system.natural_modes(), Err(ModalError::NotFinite));
    }
}
