//! Exact discretisation of ẋ = A x + B u + e over a step of length h, for inputs that are constant
//! (zero-order hold) or a ramp (first-order hold) over the step, and a constant term e (a
//! piecewise-linear model's mode: a force that is constant in that mode).
//!
//! One matrix exponential of the augmented system (Van Loan) gives all of them, the constant term
//! being one more input held at 1:
//!
//! ```text
//!       ⎡A B 0 e⎤       ⎡Φ Γ₀ Γ₁ γ⎤
//!   exp(⎢0 0 I 0⎥ h)  = ⎢0 I  hI 0⎥ ,   x(h) = Φ x(0) + Γ₀ u(0) + Γ₁ u̇ + γ
//!       ⎢0 0 0 0⎥       ⎢0 0  I  0⎥
//!       ⎣0 0 0 0⎦       ⎣0 0  0  1⎦
//! ```
//!
//! for u(t) = u(0) + u̇ t. The exponential costs microseconds, so it is computed once per step size
//! and parameter set and kept in a small cache; a step is then a few matrix-vector products whatever h.
//!
//! Generic over the numbers of states `N` and inputs `M`, with fixed-size matrices so that a step
//! never allocates; the augmented size `AUGMENTED` = N + 2M + 1 is a parameter of its own (stable Rust
//! cannot compute it in a type), checked at compile time.
//!
//! The exponential scales its matrix down by 2^s before its Padé approximant and squares s times,
//! with s from the matrix's norm: an infinite or NaN norm would make that loop practically endless.
//! So the augmented matrix is checked first (every entry finite, the norm at most
//! [`MAX_EXPONENT_NORM`]), and the result after: either exact matrices or an error, never a hang.

use std::fmt;

use nalgebra::{Const, DimMin, SMatrix, SVector};

/// The largest entry-wise 1-norm of the exponentiated matrix A·h (with B·h beside it): about a
/// hundred squarings at most, and far beyond any step a physical system asks for.
pub const MAX_EXPONENT_NORM: f64 = 1e30;

/// Why no exact step matrices could be computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ExactStepError {
    /// A·h or B·h has an entry that is not finite, or their norm exceeds [`MAX_EXPONENT_NORM`].
    TooStiff { norm: f64 },
    /// The exponential itself is not finite: the system grows beyond f64 over the step.
    Overflow,
}

impl fmt::Display for ExactStepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::TooStiff { norm } => write!(
                f,
                "the step is too long for the system's rates (the exponentiated matrix has norm {norm:e}, at most {MAX_EXPONENT_NORM:e})"
            ),
            Self::Overflow => write!(f, "the system's response over the step exceeds the range of f64"),
        }
    }
}

impl std::error::Error for ExactStepError {}

/// The exact step matrices of one system for one step size.
#[derive(Clone, Debug, PartialEq)]
pub struct Discretization<const N: usize, const M: usize> {
    /// State transition Φ = e^{Ah}.
    pub phi: SMatrix<f64, N, N>,
    /// Response to an input held over the step, Γ₀ = ∫₀ʰ e^{A(h−s)} ds B.
    pub gamma_hold: SMatrix<f64, N, M>,
    /// Response to a unit input slope over the step, Γ₁ = ∫₀ʰ e^{A(h−s)} s ds B.
    pub gamma_ramp: SMatrix<f64, N, M>,
    /// Response to the constant term over the step, γ = ∫₀ʰ e^{A(h−s)} ds e.
    pub offset: SVector<f64, N>,
}

impl<const N: usize, const M: usize> Discretization<N, M> {
    /// The step matrices of ẋ = A x + B u + e for step `h` (finite and > 0: the caller checks), or
    /// why they cannot be had: every entry of the result is finite.
    pub fn new<const AUGMENTED: usize>(
        a: &SMatrix<f64, N, N>,
        b: &SMatrix<f64, N, M>,
        e: &SVector<f64, N>,
        h: f64,
    ) -> Result<Self, ExactStepError>
    where
        Const<AUGMENTED>: DimMin<Const<AUGMENTED>, Output = Const<AUGMENTED>>,
    {
        const { assert!(AUGMENTED == N + 2 * M + 1, "AUGMENTED must be N + 2M + 1") };
        let mut m = SMatrix::<f64, AUGMENTED, AUGMENTED>::zeros();
        m.fixed_view_mut::<N, N>(0, 0).copy_from(&(a * h));
        m.fixed_view_mut::<N, M>(0, N).copy_from(&(b * h));
        m.fixed_view_mut::<M, M>(N, N + M).fill_diagonal(h);
        m.fixed_view_mut::<N, 1>(0, N + 2 * M).copy_from(&(e * h));
        // The sum of |entries|, NaN included (a NaN entry makes it NaN, which fails the test).
        let norm = m.iter().map(|x| x.abs()).sum::<f64>();
        if norm.is_nan() || norm > MAX_EXPONENT_NORM {
            return Err(ExactStepError::TooStiff { norm });
        }
        // Not `e`: that is the constant term, above.
        let exp = m.exp();
        if !exp.iter().all(|x| x.is_finite()) {
            return Err(ExactStepError::Overflow);
        }
        Ok(Self {
            phi: exp.fixed_view::<N, N>(0, 0).into_owned(),
            gamma_hold: exp.fixed_view::<N, M>(0, N).into_owned(),
            gamma_ramp: exp.fixed_view::<N, M>(0, N + M).into_owned(),
            offset: exp.fixed_view::<N, 1>(0, N + 2 * M).into_owned(),
        })
    }

    /// The state after one step from `x` with inputs `u` held over the step: x ← Φx + Γ₀u + γ.
    #[inline]
    pub fn step_held(&self, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N> {
        self.phi * x + self.gamma_hold * u + self.offset
    }

    /// The state after one step from `x` with inputs `u + u_slope·t` over the step.
    #[inline]
    pub fn step(&self, x: &SVector<f64, N>, u: &SVector<f64, M>, u_slope: &SVector<f64, M>) -> SVector<f64, N> {
        self.phi * x + self.gamma_hold * u + self.gamma_ramp * u_slope + self.offset
    }
}

/// How many (system, step size) pairs are kept: masters alternate between a few step sizes (a
/// regular step and a last, shorter one), a piecewise-linear model between a few modes.
const CACHED_ENTRIES: usize = 8;

/// Which of a model's systems (a piecewise-linear model's mode), and the step size's bits.
type Key = (u32, u64);

/// A system's (A, B, e), as [`DiscretizationCache::get`] takes them.
pub type System<'a, const N: usize, const M: usize> =
    (&'a SMatrix<f64, N, N>, &'a SMatrix<f64, N, M>, &'a SVector<f64, N>);

/// Discretisations by system and exact step size, for one parameter set; replaced by a new one when
/// the parameters change. A fixed array, so that stepping never allocates.
#[derive(Clone, Debug, Default)]
pub struct DiscretizationCache<const N: usize, const M: usize, const AUGMENTED: usize> {
    entries: [Option<(Key, Discretization<N, M>)>; CACHED_ENTRIES],
    oldest: usize,
    /// Where the last hit was: masters mostly repeat one step size, so look there first.
    last: usize,
}

impl<const N: usize, const M: usize, const AUGMENTED: usize> DiscretizationCache<N, M, AUGMENTED>
where
    Const<AUGMENTED>: DimMin<Const<AUGMENTED>, Output = Const<AUGMENTED>>,
{
    /// The discretisation of ẋ = A x + B u + e for step size `h`, computed on a miss (replacing
    /// the oldest entry). `system` names (A, B, e): the same number must always come with the same
    /// matrices, and a new parameter set needs a new cache.
    #[inline]
    pub fn get(
        &mut self,
        system: u32,
        matrices: System<'_, N, M>,
        h: f64,
    ) -> Result<&Discretization<N, M>, ExactStepError> {
        let key = (system, h.to_bits());
        // Masters mostly repeat one step size: one comparison with the last hit, the rest out of line.
        if !self.holds(self.last, key) {
            self.last = self.find_or_fill(key, matrices, h)?;
        }
        match &self.entries[self.last] {
            Some((_, discretization)) => Ok(discretization),
            None => unreachable!("entry {} holds step size {h}", self.last),
        }
    }

    fn holds(&self, slot: usize, key: Key) -> bool {
        self.entries[slot].as_ref().is_some_and(|(k, _)| *k == key)
    }

    /// The entry that holds `h`, filled on a miss.
    #[inline(never)]
    fn find_or_fill(&mut self, key: Key, (a, b, e): System<'_, N, M>, h: f64) -> Result<usize, ExactStepError> {
        if let Some(slot) = (0..CACHED_ENTRIES).find(|&slot| self.holds(slot, key)) {
            return Ok(slot);
        }
        let discretization = Discretization::new::<AUGMENTED>(a, b, e, h)?;
        let slot = self.oldest;
        self.entries[slot] = Some((key, discretization));
        self.oldest = (slot + 1) % CACHED_ENTRIES;
        Ok(slot)
    }
}

#[cfg(test)]
mod tests;
