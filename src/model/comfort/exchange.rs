//! Comfort in Model Exchange: the filters' states and the integrals behind the outputs as
//! continuous states that the importer's solver integrates, their derivatives and exact Jacobians
//! (docs/model.md, "Comfort in Model Exchange"). The time T of the r.m.s. is the solver's time since
//! the start ([`ComfortState::duration`], set by the FMU), and MTVV the largest running mean square
//! at the points the FMU is told of ([`Comfort::take_peak`]).

use iso2631::Filter;
use nalgebra::SVector;

use super::{Comfort, ComfortState, Quantity, RUNNING_TIME, WE, WK};

/// Model Exchange's comfort states, in this order: w_z (Wk, 8), w_seat (Wk, 8), w_roll (We, 6),
/// ∫aw_z², ∫aw_seat², ∫aw_roll², ∫aw_z⁴ and the running mean square m.
pub const CONTINUOUS: usize = 2 * WK + WE + 5;
const FILTERS: usize = 2 * WK + WE;
/// Where ∫aw_z², ∫aw_seat², ∫aw_roll², ∫aw_z⁴ and m are.
const SQUARES: usize = FILTERS;
const FOURTH: usize = FILTERS + 3;
const RUNNING: usize = FILTERS + 4;

/// A vector of the comfort states (or of their derivatives or variations).
pub type ComfortVector = [f64; CONTINUOUS];

impl ComfortState {
    /// Model Exchange's comfort states.
    pub fn continuous(&self) -> ComfortVector {
        let mut x = [0.0; CONTINUOUS];
        x[..WK].copy_from_slice(self.w_z.as_slice());
        x[WK..2 * WK].copy_from_slice(self.w_seat.as_slice());
        x[2 * WK..FILTERS].copy_from_slice(self.w_roll.as_slice());
        x[SQUARES..FOURTH].copy_from_slice(&self.squares);
        x[FOURTH] = self.fourth_powers;
        x[RUNNING] = self.running;
        x
    }

    /// Takes the solver's comfort states; the time and the peak stay.
    pub fn set_continuous(&mut self, x: &ComfortVector) {
        (self.w_z, self.w_seat, self.w_roll) = filters(x);
        self.squares.copy_from_slice(&x[SQUARES..FOURTH]);
        self.fourth_powers = x[FOURTH];
        self.running = x[RUNNING];
    }
}

/// The three filters' states (or their variations): w_z, w_seat, w_roll.
type Filters = (SVector<f64, WK>, SVector<f64, WK>, SVector<f64, WE>);

/// The three filters' parts of a comfort vector.
fn filters(x: &ComfortVector) -> Filters {
    (
        SVector::from_column_slice(&x[..WK]),
        SVector::from_column_slice(&x[WK..2 * WK]),
        SVector::from_column_slice(&x[2 * WK..FILTERS]),
    )
}

/// a w + b s into `out`.
fn filter_rate<const N: usize>(filter: &Filter<N>, w: &SVector<f64, N>, input: f64, out: &mut [f64]) {
    out.copy_from_slice((filter.a * w + filter.b * input).as_slice());
}

impl Comfort {
    /// The filters' part, linear in (w, z̈_v, θ̈_v): their derivatives at a point, or their
    /// variations for a variation.
    fn filter_rates(&self, (w_z, w_seat, w_roll): &Filters, zv_ddot: f64, theta_v_ddot: f64, out: &mut ComfortVector) {
        filter_rate(&self.wk, w_z, zv_ddot, &mut out[..WK]);
        filter_rate(&self.wk, w_seat, zv_ddot + self.y_seat * theta_v_ddot, &mut out[WK..2 * WK]);
        filter_rate(&self.we, w_roll, theta_v_ddot, &mut out[2 * WK..FILTERS]);
    }

    /// The weighted signals aw_z, aw_seat, aw_roll of filter states `w`: linear in them.
    fn weighted(&self, (w_z, w_seat, w_roll): &Filters) -> [f64; 3] {
        [self.wk.c.dot(&w_z.transpose()), self.wk.c.dot(&w_seat.transpose()), self.we.c.dot(&w_roll.transpose())]
    }

    /// The filters' present states.
    fn present(&self) -> Filters {
        (self.state.w_z, self.state.w_seat, self.state.w_roll)
    }

    /// The comfort states' time derivatives, the filters driven by z̈_v and θ̈_v now (0 with the
    /// `comfort` switch off: the states keep their start values).
    pub fn derivatives(&self, zv_ddot: f64, theta_v_ddot: f64) -> ComfortVector {
        let mut rate = [0.0; CONTINUOUS];
        if !self.on {
            return rate;
        }
        let w = self.present();
        self.filter_rates(&w, zv_ddot, theta_v_ddot, &mut rate);
        let aw = self.weighted(&w);
        for (square, aw) in rate[SQUARES..FOURTH].iter_mut().zip(aw) {
            *square = aw * aw;
        }
        rate[FOURTH] = aw[0].powi(4);
        rate[RUNNING] = (aw[0] * aw[0] - self.state.running) / RUNNING_TIME;
        rate
    }

    /// The derivatives' variation for a variation `dx` of the comfort states and (δz̈_v, δθ̈_v) of
    /// the filters' inputs: exact, ∂(aw²)/∂w = 2 aw c and so on.
    pub fn derivative_variation(&self, dx: &ComfortVector, d_zv_ddot: f64, d_theta_v_ddot: f64) -> ComfortVector {
        let mut variation = [0.0; CONTINUOUS];
        if !self.on {
            return variation;
        }
        let dw = filters(dx);
        self.filter_rates(&dw, d_zv_ddot, d_theta_v_ddot, &mut variation);
        let (aw, d_aw) = (self.weighted(&self.present()), self.weighted(&dw));
        for ((square, aw), d_aw) in variation[SQUARES..FOURTH].iter_mut().zip(aw).zip(d_aw) {
            *square = 2.0 * aw * d_aw;
        }
        variation[FOURTH] = 4.0 * aw[0].powi(3) * d_aw[0];
        variation[RUNNING] = (2.0 * aw[0] * d_aw[0] - dx[RUNNING]) / RUNNING_TIME;
        variation
    }

    /// An output's variation for a variation `dx` of the comfort states (with T and the peak
    /// held). Where a statistic is 0 its variation is 0, as its rate in [`Comfort::rate`].
    pub fn value_variation(&self, quantity: Quantity, dx: &ComfortVector) -> f64 {
        let d_aw = self.weighted(&filters(dx));
        let over = |numerator: f64, value: f64| if value > 0.0 { numerator / value } else { 0.0 };
        // √(S/T)' = S'/(2 T √(S/T)).
        let rms = |i: usize, quantity| over(dx[SQUARES + i], 2.0 * self.state.duration * self.value(quantity));
        match quantity {
            Quantity::AwZ => d_aw[0],
            Quantity::AwSeat => d_aw[1],
            Quantity::AwRoll => d_aw[2],
            Quantity::AwZRms => rms(0, quantity),
            Quantity::AwSeatRms => rms(1, quantity),
            Quantity::AwRollRms => rms(2, quantity),
            Quantity::AwZRunningRms => over(dx[RUNNING], 2.0 * self.value(quantity)),
            // The peak is a discrete state: it moves at accepted points only.
            Quantity::AwZMtvv => 0.0,
            Quantity::VdvZ => over(dx[FOURTH], 4.0 * self.value(quantity).powi(3)),
        }
    }

    /// Model Exchange's T: the solver's time since the start.
    pub fn set_duration(&mut self, duration: f64) {
        self.state.duration = duration;
    }

    /// MTVV at a point the solver accepted (a completed step, an event, the initialization): the
    /// peak takes the running mean square there.
    pub fn take_peak(&mut self) {
        self.state.peak = self.state.peak.max(self.state.running);
    }
}
