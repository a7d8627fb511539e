//! One weighted channel's exact panel: the ISO 2631-1 filter appended to the vehicle's mode, and
//! the matrix exponential of the whole (vehicle, filter, held inputs, input slopes, constant term)
//! over a panel and at its Gauss–Legendre nodes (docs/model.md, "ISO 2631-1 comfort").

use exact_lti::{ExactStepError, MAX_EXPONENT_NORM};
use iso2631::Filter;
use nalgebra::{Const, DimMin, RowSVector, SMatrix, SVector};

use crate::model::balancing::balancing;
use crate::model::state_space::{InputVector, StateSpace, StateVector, INPUTS, STATES};

/// Gauss–Legendre nodes per panel: exact for polynomials of degree 15, so with panels of
/// 4ρL ≤ [`PANEL_RATE`] its error on aw⁴ is below 1e-16 relative (docs/model.md).
pub const NODES: usize = 8;

/// The 8-point Gauss–Legendre nodes on [−1, 1] (the positive half; the rule is symmetric) and
/// their weights (Abramowitz & Stegun, Table 25.4).
const GL_NODES: [f64; 4] =
    [0.183_434_642_495_649_8, 0.525_532_409_916_329, 0.796_666_477_413_626_7, 0.960_289_856_497_536_3];
const GL_WEIGHTS: [f64; 4] =
    [0.362_683_783_378_362, 0.313_706_645_877_887_27, 0.222_381_034_453_374_48, 0.101_228_536_290_376_26];

/// The largest 4ρL of a panel, ρ a bound on the augmented system's eigenvalues: the rule's error
/// on e^{4ρt} is then (4ρL)¹⁶ (8!)⁴/(17 (16!)³) ≈ 1.7e-23 · 2.6¹⁶ < 1e-16 of the integral.
pub const PANEL_RATE: f64 = 2.6;

/// The nodes and weights of the rule on [0, length]: (s_i, w_i) with Σ w_i f(s_i) ≈ ∫₀ᴸ f.
pub fn rule(length: f64) -> [(f64, f64); NODES] {
    let half = 0.5 * length;
    let mut points = [(0.0, 0.0); NODES];
    for (i, (x, w)) in GL_NODES.iter().zip(GL_WEIGHTS).enumerate() {
        points[3 - i] = (half * (1.0 - x), half * w);
        points[4 + i] = (half * (1.0 + x), half * w);
    }
    points
}

/// One channel over one panel: with z = (x, w, u, 1, u̇) at the panel's start (vehicle state,
/// filter state, inputs, 1, the inputs' slopes: the slopes last, so that held inputs skip them),
/// the filter state at its end is `transition·z` and the weighted signal at node i is
/// `nodes.row(i)·z`. `K` = STATES + NF + 2·INPUTS + 1.
#[derive(Clone, Debug)]
pub struct Panel<const NF: usize, const K: usize> {
    pub transition: SMatrix<f64, NF, K>,
    pub nodes: SMatrix<f64, NODES, K>,
}

/// The affine signal a filter weights, s = c x + d u + s₀, in one mode.
#[derive(Clone, Copy, Debug)]
pub struct SignalRow {
    pub c: RowSVector<f64, STATES>,
    pub d: RowSVector<f64, INPUTS>,
    pub offset: f64,
}

/// The largest ‖B‖∞·L (B the balanced generator) for which the node rows are summed as Taylor
/// series: its terms then fall from the start, and their sum loses at most e⁴ ≈ 55 units of
/// rounding to cancellation. Beyond it each node takes an exponential of its own.
const TAYLOR_NORM: f64 = 4.0;

/// The most Taylor terms (4^k/k! < 1e-18 from k = 40 on); the sum stops earlier once its terms
/// fall below 1e-18 of the first.
const TAYLOR_TERMS: usize = 48;

impl<const NF: usize, const K: usize> Panel<NF, K> {
    /// The panel of `filter` driven by `signal` of `system` over `length` (finite, > 0).
    ///
    /// The generator M is first balanced, B = D⁻¹MD with D diagonal (powers of two, so exactly):
    /// the vehicle's positions, rates and the filter's states differ in scale by ω and more, and
    /// balanced, ‖B‖L is about ρL ≤ 0.65 where ‖M‖L is ~10³, so the exponential needs neither
    /// squarings nor a high Padé degree. e^{ML} = D e^{BL} D⁻¹ gives the filter's rows; the
    /// weighted signal's rows at the nodes, (c D) e^{B s} D⁻¹, are Taylor series of one row,
    /// Σ (c D) Bᵏ sᵏ/k!, a row-matrix product per term instead of an exponential per node.
    pub fn new(
        system: &StateSpace,
        signal: &SignalRow,
        filter: &Filter<NF>,
        length: f64,
    ) -> Result<Self, ExactStepError>
    where
        Const<K>: DimMin<Const<K>, Output = Const<K>>,
    {
        const { assert!(K == STATES + NF + 2 * INPUTS + 1, "K must be STATES + NF + 2·INPUTS + 1") };
        let m = generator::<NF, K>(system, signal, filter);
        let d = balancing(&m);
        let b = SMatrix::<f64, K, K>::from_fn(|i, j| m[(i, j)] * d[j] / d[i]);
        // The filter's rows of e^{Mt} = D e^{Bt} D⁻¹.
        let filter_rows = |t: f64| -> Result<SMatrix<f64, NF, K>, ExactStepError> {
            let bt = b * t;
            let norm = bt.iter().map(|x| x.abs()).sum::<f64>();
            if norm.is_nan() || norm > MAX_EXPONENT_NORM {
                return Err(ExactStepError::TooStiff { norm });
            }
            let exp = bt.exp();
            let rows = SMatrix::<f64, NF, K>::from_fn(|i, j| exp[(STATES + i, j)] * d[STATES + i] / d[j]);
            if rows.iter().all(|x| x.is_finite()) {
                Ok(rows)
            } else {
                Err(ExactStepError::Overflow)
            }
        };
        // The output row over the augmented state, balanced: (0, c_f, 0) D.
        let mut output = RowSVector::<f64, K>::zeros();
        for i in 0..NF {
            output[STATES + i] = filter.c[i] * d[STATES + i];
        }
        let b_norm = (0..K).map(|i| b.row(i).iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max);
        let mut nodes = SMatrix::<f64, NODES, K>::zeros();
        let points = rule(length);
        if b_norm * length <= TAYLOR_NORM {
            // term_k = (c D) Bᵏ Lᵏ/k!, and node i gets Σ term_k (s_i/L)ᵏ.
            let mut term = output;
            let first = output.iter().map(|x| x.abs()).sum::<f64>();
            let mut powers = [1.0; NODES];
            for k in 0..TAYLOR_TERMS {
                for (i, ((s, _), power)) in points.iter().zip(&mut powers).enumerate() {
                    let mut row = nodes.row_mut(i);
                    row += term * *power;
                    *power *= s / length;
                }
                term = term * b * (length / (k + 1) as f64);
                // ‖t B‖₁ ≤ ‖t‖₁‖B‖∞, so once k + 1 > ‖B‖∞L every later term is smaller still:
                // stop when they cannot change a bit.
                let size = term.iter().map(|x| x.abs()).sum::<f64>();
                if (k + 1) as f64 > b_norm * length && size <= 1e-18 * first {
                    break;
                }
            }
            for (mut column, scale) in nodes.column_iter_mut().zip(d) {
                column.unscale_mut(scale);
            }
        } else {
            for (i, (s, _)) in points.iter().enumerate() {
                nodes.set_row(i, &(filter.c * filter_rows(*s)?));
            }
        }
        if !nodes.iter().all(|x| x.is_finite()) {
            return Err(ExactStepError::Overflow);
        }
        Ok(Self { transition: filter_rows(length)?, nodes })
    }
}

/// The generator of the channel's augmented system over (x, w, u, 1, u̇): vehicle rows
/// [A 0 B e 0], filter rows [b_f c  a_f  b_f d  b_f s₀  0], the inputs' rows [0 0 0 0 I] (their
/// rate is the slopes), and zeros.
pub(super) fn generator<const NF: usize, const K: usize>(
    system: &StateSpace,
    signal: &SignalRow,
    filter: &Filter<NF>,
) -> SMatrix<f64, K, K> {
    let (w, u, one, du) = (STATES, STATES + NF, STATES + NF + INPUTS, STATES + NF + INPUTS + 1);
    let mut m = SMatrix::<f64, K, K>::zeros();
    m.fixed_view_mut::<STATES, STATES>(0, 0).copy_from(&system.a);
    m.fixed_view_mut::<STATES, INPUTS>(0, u).copy_from(&system.b);
    m.fixed_view_mut::<STATES, 1>(0, one).copy_from(&system.e);
    m.fixed_view_mut::<NF, STATES>(w, 0).copy_from(&(filter.b * signal.c));
    m.fixed_view_mut::<NF, NF>(w, w).copy_from(&filter.a);
    m.fixed_view_mut::<NF, INPUTS>(w, u).copy_from(&(filter.b * signal.d));
    m.fixed_view_mut::<NF, 1>(w, one).copy_from(&(filter.b * signal.offset));
    m.fixed_view_mut::<INPUTS, INPUTS>(u, du).fill_with_identity();
    m
}

/// z = (x, w, u, 1, u̇), the vector a panel's rows multiply.
#[inline(always)]
pub fn augmented<const NF: usize, const K: usize>(
    x: &StateVector,
    w: &SVector<f64, NF>,
    u: &InputVector,
    du: &InputVector,
) -> [f64; K] {
    let mut z = [0.0; K];
    z[..STATES].copy_from_slice(x.as_slice());
    z[STATES..STATES + NF].copy_from_slice(w.as_slice());
    z[STATES + NF..STATES + NF + INPUTS].copy_from_slice(u.as_slice());
    z[STATES + NF + INPUTS] = 1.0;
    z[K - INPUTS..].copy_from_slice(du.as_slice());
    z
}

/// The first columns of z that count: all, or without the slopes when the inputs are held.
pub const fn columns<const K: usize>(held: bool) -> usize {
    if held {
        K - INPUTS
    } else {
        K
    }
}

impl<const NF: usize, const K: usize> Panel<NF, K> {
    /// (transition·z, nodes·z) over the first `columns` columns: column sweeps over the
    /// column-major storage, which the compiler turns into packed multiplies and adds (twice as
    /// wide where the caller enables AVX); nalgebra's generic product of these sizes costs
    /// several times more.
    #[inline(always)]
    pub fn apply(&self, z: &[f64; K], columns: usize) -> ([f64; NF], [f64; NODES]) {
        let (transition, nodes) = (&self.transition.data.0, &self.nodes.data.0);
        let (mut w, mut values) = ([0.0; NF], [0.0; NODES]);
        for j in 0..columns {
            let factor = z[j];
            for (total, entry) in w.iter_mut().zip(&transition[j]) {
                *total += entry * factor;
            }
            for (total, entry) in values.iter_mut().zip(&nodes[j]) {
                *total += entry * factor;
            }
        }
        (w, values)
    }
}
