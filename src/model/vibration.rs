//! The natural modes of a mode's equations (docs/model.md, "Natural modes"): the undamped natural
//! frequency ω_n and damping ratio ζ of each of the four modes, from the eigenvalues of A.
//!
//! A complex pair λ, λ̄ is one mode: ω_n = |λ|, ζ = −Re λ/|λ|. Real eigenvalues come in an even
//! number and are paired by their mode shapes: the pairing whose position parts are most nearly
//! parallel, summed over the pairs (the two real eigenvalues of one overdamped mode share its
//! shape exactly under proportional damping and nearly otherwise); a pair l₁, l₂ gives
//! ω_n = √(l₁l₂), ζ = −(l₁ + l₂)/(2√(l₁l₂)).

use std::fmt;

use nalgebra::{Complex, Matrix4, SMatrix, Schur, Vector4, SVD};

use super::state_space::{StateSpace, STATES};

/// Four degrees of freedom, four modes.
pub const MODES: usize = STATES / 2;

/// The slowest mode, relative to the balanced A's largest entry, told apart from a zero
/// eigenvalue: rounding splits the double zero of a rigid-body motion into a pair of up to √ε
/// (1.5·10⁻⁸) times that entry, 3·10⁻⁹ on the modes with wheels in the air. Ten times the split's
/// bound; the study's mode that slow needs parameters some 10⁷ apart.
pub const RESOLUTION: f64 = 1e-7;

/// The Schur iteration's limit: an 8×8 converges in a few dozen sweeps; far more means the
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
    /// The eigenvalue iteration did not converge.
    NoConvergence,
    /// A mode of two real eigenvalues that are not both < 0: a zero eigenvalue (a rigid-body
    /// motion) or a growing one, so no natural frequency.
    NotOscillating { eigenvalues: [f64; 2] },
    /// A mode slower than [`RESOLUTION`] times A's largest balanced entry `scale`, which the
    /// eigenvalues cannot tell from a zero one.
    Unresolved { omega_n: f64, scale: f64 },
}

impl fmt::Display for ModalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotFinite => write!(f, "the natural modes are not finite: the system matrix overflows"),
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

impl StateSpace {
    /// The natural modes of ẋ = A x: ω_n and ζ of each, sorted by ω_n.
    pub fn natural_modes(&self) -> Result<NaturalModes, ModalError> {
        let (eigenvalues, scale) = self.eigenvalues()?;
        let mut modes = [(0.0, 0.0); MODES];
        let mut count = 0;
        let mut reals = [0.0; STATES];
        let mut real_count = 0;
        for lambda in &eigenvalues {
            // The 2×2 blocks of the real Schur form give a pair λ, λ̄ with exactly opposite
            // imaginary parts; its 1×1 blocks give exactly real eigenvalues.
            if lambda.im > 0.0 {
                let omega = lambda.norm();
                modes[count] = (omega, -lambda.re / omega);
                count += 1;
            } else if lambda.im == 0.0 {
                reals[real_count] = lambda.re;
                real_count += 1;
            }
        }
        let reals = &reals[..real_count];
        let mut shapes = [Vector4::zeros(); STATES];
        for (shape, &lambda) in shapes.iter_mut().zip(reals) {
            *shape = self.mode_shape(lambda);
        }
        for (i, j) in best_pairing(&shapes[..real_count]).iter().take(real_count / 2) {
            let (l1, l2) = (reals[*i], reals[*j]);
            if !(l1 < 0.0 && l2 < 0.0) {
                return Err(ModalError::NotOscillating { eigenvalues: [l1, l2] });
            }
            let omega = (l1 * l2).sqrt();
            modes[count] = (omega, -(l1 + l2) / (2.0 * omega));
            count += 1;
        }
        debug_assert_eq!(count, MODES, "eigenvalues {eigenvalues:?}");
        modes.sort_by(|a, b| a.0.total_cmp(&b.0));
        let result = NaturalModes { omega_n: modes.map(|m| m.0), zeta: modes.map(|m| m.1) };
        if !super::all_finite(&result.omega_n) || !super::all_finite(&result.zeta) {
            return Err(ModalError::NotFinite);
        }
        if result.omega_n[0] < RESOLUTION * scale {
            return Err(ModalError::Unresolved { omega_n: result.omega_n[0], scale });
        }
        Ok(result)
    }

    /// The eigenvalues of A, of a balanced copy, and that copy's largest entry: nalgebra does
    /// not balance, and A's entries span the squares of its frequencies (1 above, M⁻¹K below),
    /// which costs a slow mode digits (3·10⁻¹⁰ relative for one 6000 times slower than the
    /// fastest with one scale for all rates, 10⁻¹⁵ balanced per state).
    fn eigenvalues(&self) -> Result<([Complex<f64>; STATES], f64), ModalError> {
        if !super::all_finite(self.a.as_slice()) {
            return Err(ModalError::NotFinite);
        }
        let balanced = balance(self.a);
        let schur = Schur::try_new(balanced, f64::EPSILON, MAX_SCHUR_ITERATIONS).ok_or(ModalError::NoConvergence)?;
        Ok((schur.complex_eigenvalues().into(), balanced.amax()))
    }

    /// The position part φ of the eigenvector of a real eigenvalue λ (the eigenvector is
    /// (φ, λφ)), unit length: the null vector of λ²I + λ M⁻¹C_d + M⁻¹K, read from A's lower half
    /// (−M⁻¹K, −M⁻¹C_d). Its smallest singular vector, which stays defined when rounding leaves
    /// the matrix not quite singular.
    fn mode_shape(&self, lambda: f64) -> Vector4<f64> {
        let stiffness = self.a.fixed_view::<4, 4>(4, 0);
        let damping = self.a.fixed_view::<4, 4>(4, 4);
        let quadratic = Matrix4::identity() * (lambda * lambda) - damping * lambda - stiffness;
        let svd = SVD::new(quadratic, false, true);
        let smallest = svd.singular_values.imin();
        let v_t = svd.v_t.expect("asked for V");
        v_t.row(smallest).transpose()
    }
}

/// D⁻¹ A D for the diagonal D of powers of 2 that makes each state's row and column of similar
/// size (the Parlett–Reinsch balancing that LAPACK's eigensolvers apply first): a similarity, so
/// the same eigenvalues, and exact, since powers of 2 only shift exponents.
fn balance(mut a: SMatrix<f64, STATES, STATES>) -> SMatrix<f64, STATES, STATES> {
    // A sweep that changes nothing ends it; each scaling reduces the summed row and column norms
    // by 5 %, so a finite matrix settles in a few sweeps (the limit is a guard, not expected).
    for _ in 0..100 {
        let mut changed = false;
        for i in 0..STATES {
            let off_diagonal = |sum: f64, (j, x): (usize, &f64)| if j == i { sum } else { sum + x.abs() };
            let mut column = a.column(i).iter().enumerate().fold(0.0, off_diagonal);
            let row = a.row(i).iter().enumerate().fold(0.0, off_diagonal);
            if column == 0.0 || row == 0.0 {
                continue;
            }
            let before = column + row;
            let mut f = 1.0;
            while column < row / 2.0 {
                f *= 2.0;
                column *= 4.0;
            }
            while column > row * 2.0 {
                f /= 2.0;
                column /= 4.0;
            }
            if (column + row) / f < 0.95 * before {
                changed = true;
                a.row_mut(i).unscale_mut(f);
                a.column_mut(i).scale_mut(f);
            }
        }
        if !changed {
            break;
        }
    }
    a
}

/// The pairs (indices into `shapes`) of the perfect matching that maximises the summed |cos| of
/// the angles between paired shapes; the first `shapes.len() / 2` entries are used. At most 105
/// matchings of eight: an exhaustive search.
fn best_pairing(shapes: &[Vector4<f64>]) -> [(usize, usize); MODES] {
    struct Search<'a> {
        shapes: &'a [Vector4<f64>],
        pairs: [(usize, usize); MODES],
        best: (f64, [(usize, usize); MODES]),
    }
    impl Search<'_> {
        fn extend(&mut self, unpaired: u32, depth: usize, score: f64) {
            if unpaired == 0 {
                if score > self.best.0 {
                    self.best = (score, self.pairs);
                }
                return;
            }
            let i = unpaired.trailing_zeros() as usize;
            let rest = unpaired & !(1 << i);
            let mut others = rest;
            while others != 0 {
                let j = others.trailing_zeros() as usize;
                others &= !(1 << j);
                self.pairs[depth] = (i, j);
                let similarity = self.shapes[i].dot(&self.shapes[j]).abs();
                self.extend(rest & !(1 << j), depth + 1, score + similarity);
            }
        }
    }
    let mut search = Search { shapes, pairs: [(0, 0); MODES], best: (f64::NEG_INFINITY, [(0, 0); MODES]) };
    search.extend((1 << shapes.len()) - 1, 0, 0.0);
    search.best.1
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Parameters;

    #[test]
    fn shapes_pair_the_real_eigenvalues_they_share() {
        let x = Vector4::new(1.0, 0.0, 0.0, 0.0);
        let y = Vector4::new(0.0, 1.0, 0.0, 0.0);
        let tilted = Vector4::new(0.99, 0.141, 0.0, 0.0).normalize();
        let pairs = best_pairing(&[x, y, -tilted, Vector4::new(0.1, -0.995, 0.0, 0.0).normalize()]);
        assert_eq!(&pairs[..2], &[(0, 2), (1, 3)]);
        assert_eq!(best_pairing(&[]), [(0, 0); MODES], "nothing to pair");
    }

    #[test]
    fn a_wheel_off_the_road_leaves_a_rigid_body_mode() {
        use crate::model::{Mode, SideMode, Stop, Tyre};
        let both_in_air = Mode([SideMode { tyre: Tyre::Air, stop: Stop::Free }; 2]);
        let system = StateSpace::of_mode(&Parameters::default(), both_in_air);
        // Nothing holds the vehicle: heave and roll of the whole have double zero eigenvalues,
        // which rounding splits into a tiny pair, real or complex.
        let modes = system.natural_modes();
        assert!(matches!(modes, Err(ModalError::NotOscillating { .. } | ModalError::Unresolved { .. })), "{modes:?}");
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
