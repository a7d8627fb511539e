//! Random-road statistics of the study's linear half vehicle without simulation: the stationary
//! r.m.s. of its responses to an ISO 8608 random road on both tracks, and the probability that a
//! wheel's load goes negative, as exact integrals of the frequency response over the road's band
//! (docs/model.md, "Random roads without simulation").
//!
//! The symmetric vehicle's heave and roll are two independent 2-DOF oscillators
//! ([`quarter_car::QuarterCar`]), driven by the mean height z_h = (z_0l + z_0r)/2 and the roll
//! θ_0 = (z_0l − z_0r)/(2b) of the road. Within the band the road's rate is white, and with the
//! right track ρ·left + √(1 − ρ²)·independent, z_h and θ_0 are uncorrelated with rate spectra
//! G_v (1 + ρ)/2 and G_v (1 − ρ)/(2b²), G_v = 4π² G_d(n_0) n_0² V that of one track. Each output's
//! variance is then G/(2π) ∫|R(jω)|² dω over the band, in closed form ([`modal`]).

pub mod cli;
pub mod modal;
pub mod quarter_car;

use std::cell::Cell;
use std::f64::consts::{PI, SQRT_2};
use std::fmt;

use halfvehicleroll::model::{HalfVehicle, ParameterError, Parameters};
use nalgebra::{DMatrix, DVector};
use roads::iso8608::{Iso8608Error, Iso8608Settings, RoadClass, ISO_BAND, REFERENCE_FREQUENCY};

use modal::{Frequencies, Modal, Unbounded};
use quarter_car::{QuarterCar, Response};

/// The seat's default lateral offset y_seat, m (toward the left wheel).
pub const DEFAULT_Y_SEAT: f64 = 0.4;

/// Where the road's spectrum acts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Band {
    /// Spatial frequencies n₁ < n < n₂, cycles/m: RoadProfile's (ISO 8608's 0.011–2.83 by default).
    Spatial(f64, f64),
    /// The rate white at every frequency: the classical idealisation. Responses that do not fall
    /// off at both ends (θ_v; the tyre load with tyre damping, c_t ẇ) have an infinite r.m.s.
    /// there, reported as `f64::INFINITY`.
    WhiteUnbounded,
}

/// An ISO 8608 random road under both wheels as RoadProfile builds it (crates/roads/src/iso8608.rs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RandomRoad {
    pub class: RoadClass,
    /// V, m/s.
    pub speed: f64,
    /// ρ in [0, 1]: the right track's coherence with the left is ρ².
    pub rho: f64,
    pub band: Band,
}

impl RandomRoad {
    /// RoadProfile's defaults: ISO 8608's band and independent tracks (`iso_rho` = 0).
    pub fn new(class: RoadClass, speed: f64) -> Self {
        Self { class, speed, rho: 0.0, band: Band::Spatial(ISO_BAND.0, ISO_BAND.1) }
    }

    /// The road crate's own rules for V, ρ and the band, and its words.
    pub fn check(&self) -> Result<(), Iso8608Error> {
        let mut settings = Iso8608Settings::new(self.class, self.speed, 0);
        settings.coherence = self.rho;
        if let Band::Spatial(low, high) = self.band {
            settings.band = (low, high);
        }
        settings.check()
    }

    /// G_v, the one-sided PSD of one track's rate, (m/s)²/Hz: (2πf)² G_d(f/V)/V, constant.
    pub fn rate_psd(&self) -> f64 {
        4.0 * PI * PI * self.class.reference_psd() * REFERENCE_FREQUENCY * REFERENCE_FREQUENCY * self.speed
    }

    fn frequencies(&self) -> Frequencies {
        match self.band {
            Band::Spatial(low, high) => Frequencies::Band(2.0 * PI * self.speed * low, 2.0 * PI * self.speed * high),
            Band::WhiteUnbounded => Frequencies::Unbounded,
        }
    }
}

/// The ISO 2631-1 weightings in pole–residue form, computed once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Weightings {
    pub wk: Modal,
    pub we: Modal,
}

impl Weightings {
    pub fn iso2631() -> Self {
        fn modal<const N: usize>(filter: iso2631::Filter<N>) -> Modal {
            let a = DMatrix::from_fn(N, N, |i, j| filter.a[(i, j)]);
            let (b, c) = (DVector::from_fn(N, |i, _| filter.b[i]), DVector::from_fn(N, |i, _| filter.c[i]));
            Modal::of_realization(&a, &b, &c)
        }
        Self { wk: modal(iso2631::wk()), we: modal(iso2631::we()) }
    }
}

/// The stationary statistics, r.m.s. values in SI units; each array is (left, right).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Statistics {
    /// z̈_v, m/s².
    pub zv_ddot: f64,
    /// Wk(z̈_v), m/s².
    pub aw_z: f64,
    /// Wk(z̈_v + y_seat θ̈_v), m/s².
    pub aw_seat: f64,
    /// We(θ̈_v), rad/s².
    pub aw_roll: f64,
    /// θ_v, rad.
    pub theta_v: f64,
    /// δ_l, δ_r, m.
    pub spring_deflection: [f64; 2],
    /// F_t,l, F_t,r (dynamic), N.
    pub tyre_force: [f64; 2],
    /// P(F_z < 0) = Φ(−F_s/σ_Ft) of each wheel.
    pub lift_off: [f64; 2],
}

/// Why no statistics.
#[derive(Clone, Debug, PartialEq)]
pub enum SpectralError {
    Road(Iso8608Error),
    /// What the FMU refuses too.
    Parameter(ParameterError),
    /// tyre_lift_off or bump stops: the statistics are those of the linear model only.
    NotLinear(&'static str),
    /// No damping (c = c_t = 0): an undamped mode in the band has an unbounded response.
    Undamped,
    Seat(f64),
    /// The closed form gave what rounding makes of extreme parameters: not finite, or negative.
    NotFinite(&'static str),
}

impl fmt::Display for SpectralError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Self::Road(error) => error.fmt(f),
            Self::Parameter(error) => error.fmt(f),
            Self::NotLinear(what) => write!(
                f,
                "{what}: the random-road statistics are those of the linear model (both wheels on the road, no \
                 bump stop); its P(lift-off) tells where that model stops being valid"
            ),
            Self::Undamped => {
                f.write_str("c = c_t = 0: the undamped modes have an unbounded response on a random road")
            }
            Self::Seat(y) => write!(f, "y_seat = {y} is refused: it must be a finite offset in metres"),
            Self::NotFinite(what) => {
                write!(f, "the variance of {what} is not a finite number >= 0 for these parameters")
            }
        }
    }
}

impl std::error::Error for SpectralError {}

impl From<Iso8608Error> for SpectralError {
    fn from(error: Iso8608Error) -> Self {
        Self::Road(error)
    }
}

/// The heave oscillator (m_v over m_a, 2k, 2c, 2k_t, 2c_t) and the roll one (I_vx over I_ax,
/// 2kd², 2cd², 2k_t b², 2c_t b²).
pub fn heave_and_roll(p: &Parameters) -> [QuarterCar; 2] {
    let (d2, b2) = (p.d * p.d, p.b * p.b);
    [
        QuarterCar { m1: p.m_v, m2: p.m_a, k1: 2.0 * p.k, c1: 2.0 * p.c, k2: 2.0 * p.k_t, c2: 2.0 * p.c_t },
        QuarterCar {
            m1: p.i_vx,
            m2: p.i_ax,
            k1: 2.0 * p.k * d2,
            c1: 2.0 * p.c * d2,
            k2: 2.0 * p.k_t * b2,
            c2: 2.0 * p.c_t * b2,
        },
    ]
}

/// Refuses what the linear statistics cannot describe.
pub fn check_parameters(p: &Parameters) -> Result<(), SpectralError> {
    HalfVehicle::check(p).map_err(SpectralError::Parameter)?;
    if p.tyre_lift_off {
        return Err(SpectralError::NotLinear("tyre_lift_off = true"));
    }
    if p.has_bump_stops() {
        return Err(SpectralError::NotLinear("k_stop > 0 (bump stops)"));
    }
    if p.c == 0.0 && p.c_t == 0.0 {
        return Err(SpectralError::Undamped);
    }
    Ok(())
}

/// Φ(−x) of the standard normal distribution.
fn normal_tail(x: f64) -> f64 {
    0.5 * libm::erfc(x / SQRT_2)
}

/// P(F_z < 0) = Φ(−F_s/σ) of a Gaussian dynamic load of r.m.s. σ on the static load F_s.
pub fn lift_off_probability(static_load: f64, tyre_force_rms: f64) -> f64 {
    if tyre_force_rms > 0.0 {
        normal_tail(static_load / tyre_force_rms)
    } else {
        0.0
    }
}

/// A quantity with a stationary variance, as a sum of uncorrelated heave and roll responses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    ZvDdot,
    AwZ,
    AwSeat,
    AwRoll,
    ThetaV,
    /// Either side's: δ = δ_h ± d δ_θ.
    SpringDeflection,
    /// Either side's: F_t = F_h/2 ± M_θ/(2b).
    TyreForce,
}

#[derive(Clone, Copy)]
enum Weight {
    None,
    Wk,
    We,
}

/// (heave 0 or roll 1, response, weighting, factor) of each term of a quantity's variance.
type Term = (usize, Response, Weight, f64);

/// The half vehicle on a road: its two oscillators, their poles and their inputs' rate spectra.
pub struct Vehicle<'w> {
    cars: [QuarterCar; 2],
    poles: [quarter_car::Poles; 2],
    /// The one-sided rate PSD of z_h and of θ_0, per Hz.
    spectra: [f64; 2],
    frequencies: Frequencies,
    band_hz: (f64, f64),
    d: f64,
    b: f64,
    /// F_s, N.
    static_load: f64,
    y_seat: f64,
    weightings: &'w Weightings,
    /// Each term's variance once computed, by [`Vehicle::slot`]: aw_seat shares aw_z's.
    computed: [Cell<Option<f64>>; 24],
}

impl<'w> Vehicle<'w> {
    /// Checks the road, the parameters and the seat.
    pub fn new(
        p: &Parameters,
        road: &RandomRoad,
        y_seat: f64,
        weightings: &'w Weightings,
    ) -> Result<Self, SpectralError> {
        road.check()?;
        check_parameters(p)?;
        Self::checked(p, road, y_seat, weightings)
    }

    /// For a road and parameters already checked (a sweep checks its road once, and each design
    /// with [`check_parameters`]): only the seat.
    pub fn checked(
        p: &Parameters,
        road: &RandomRoad,
        y_seat: f64,
        weightings: &'w Weightings,
    ) -> Result<Self, SpectralError> {
        if !y_seat.is_finite() {
            return Err(SpectralError::Seat(y_seat));
        }
        let g = road.rate_psd();
        let cars = heave_and_roll(p);
        let frequencies = road.frequencies();
        let band_hz = match frequencies {
            Frequencies::Band(low, high) => (low / (2.0 * PI), high / (2.0 * PI)),
            Frequencies::Unbounded => (0.0, f64::INFINITY),
        };
        Ok(Self {
            poles: cars.map(|car| car.poles()),
            cars,
            spectra: [g * (1.0 + road.rho) / 2.0, g * (1.0 - road.rho) / (2.0 * p.b * p.b)],
            frequencies,
            band_hz,
            d: p.d,
            b: p.b,
            static_load: p.static_tyre_load(),
            y_seat,
            weightings,
            computed: Default::default(),
        })
    }

    fn slot((side, response, weight, _): Term) -> usize {
        (side * 4 + response as usize) * 3 + weight as usize
    }

    fn terms(&self, quantity: Quantity) -> ([Term; 2], usize) {
        let (heave, roll) = (0, 1);
        let none = (heave, Response::Acceleration, Weight::None, 0.0);
        match quantity {
            Quantity::ZvDdot => ([(heave, Response::Acceleration, Weight::None, 1.0), none], 1),
            Quantity::AwZ => ([(heave, Response::Acceleration, Weight::Wk, 1.0), none], 1),
            Quantity::AwSeat => (
                [
                    (heave, Response::Acceleration, Weight::Wk, 1.0),
                    (roll, Response::Acceleration, Weight::Wk, self.y_seat * self.y_seat),
                ],
                2,
            ),
            Quantity::AwRoll => ([(roll, Response::Acceleration, Weight::We, 1.0), none], 1),
            Quantity::ThetaV => ([(roll, Response::Displacement, Weight::None, 1.0), none], 1),
            Quantity::SpringDeflection => (
                [
                    (heave, Response::Deflection, Weight::None, 1.0),
                    (roll, Response::Deflection, Weight::None, self.d * self.d),
                ],
                2,
            ),
            Quantity::TyreForce => (
                [
                    (heave, Response::TyreForce, Weight::None, 0.25),
                    (roll, Response::TyreForce, Weight::None, 0.25 / (self.b * self.b)),
                ],
                2,
            ),
        }
    }

    /// The term's response to its input's rate, weighted.
    fn modal(&self, (side, response, weight, _): Term) -> Modal {
        let modal = self.cars[side].response_to_rate(response, &self.poles[side]);
        match weight {
            Weight::None => modal,
            Weight::Wk => modal.cascade(&self.weightings.wk),
            Weight::We => modal.cascade(&self.weightings.we),
        }
    }

    /// The stationary variance: Σ factor · G_side/(2π) ∫|R(jω)|² dω over the band (infinite over
    /// an unbounded band where the response does not fall off).
    pub fn variance(&self, quantity: Quantity) -> Result<f64, SpectralError> {
        let (terms, count) = self.terms(quantity);
        let mut sum = 0.0;
        for term in &terms[..count] {
            let spectrum = self.spectra[term.0];
            if term.3 * spectrum == 0.0 {
                continue;
            }
            let cached = &self.computed[Self::slot(*term)];
            let variance = match cached.get() {
                Some(variance) => variance,
                None => match self.modal(*term).integral_of_square(self.frequencies) {
                    Ok(integral) => spectrum / (2.0 * PI) * integral,
                    Err(Unbounded::Undamped) => return Err(SpectralError::Undamped),
                    Err(Unbounded::Band) => f64::INFINITY,
                },
            };
            cached.set(Some(variance));
            sum += term.3 * variance;
        }
        if sum >= 0.0 && (sum.is_finite() || self.frequencies == Frequencies::Unbounded) {
            Ok(sum)
        } else {
            Err(SpectralError::NotFinite(quantity.name()))
        }
    }

    /// The one-sided PSD at `f` Hz, per Hz: Σ factor · G_side · |R(j2πf)|² within the band.
    pub fn spectral_density(&self, quantity: Quantity, f: f64) -> f64 {
        if !(self.band_hz.0..=self.band_hz.1).contains(&f) {
            return 0.0;
        }
        let (terms, count) = self.terms(quantity);
        let s = modal::C64::new(0.0, 2.0 * PI * f);
        terms[..count].iter().map(|term| term.3 * self.spectra[term.0] * self.modal(*term).at(s).norm_sqr()).sum()
    }

    /// Every statistic.
    pub fn statistics(&self) -> Result<Statistics, SpectralError> {
        let rms = |quantity| self.variance(quantity).map(f64::sqrt);
        let (deflection, tyre) = (rms(Quantity::SpringDeflection)?, rms(Quantity::TyreForce)?);
        let lift_off = lift_off_probability(self.static_load, tyre);
        Ok(Statistics {
            zv_ddot: rms(Quantity::ZvDdot)?,
            aw_z: rms(Quantity::AwZ)?,
            aw_seat: rms(Quantity::AwSeat)?,
            aw_roll: rms(Quantity::AwRoll)?,
            theta_v: rms(Quantity::ThetaV)?,
            spring_deflection: [deflection; 2],
            tyre_force: [tyre; 2],
            lift_off: [lift_off; 2],
        })
    }

    /// The band in Hz (0 to ∞ when unbounded).
    pub fn band_hz(&self) -> (f64, f64) {
        self.band_hz
    }
}

impl Quantity {
    pub fn name(self) -> &'static str {
        match self {
            Self::ZvDdot => "z̈_v",
            Self::AwZ => "aw_z",
            Self::AwSeat => "aw_seat",
            Self::AwRoll => "aw_roll",
            Self::ThetaV => "θ_v",
            Self::SpringDeflection => "the spring deflection",
            Self::TyreForce => "the dynamic tyre load",
        }
    }
}

/// The statistics of the linear half vehicle `p` on `road`, with the seat at `y_seat`.
pub fn statistics(p: &Parameters, road: &RandomRoad, y_seat: f64, w: &Weightings) -> Result<Statistics, SpectralError> {
    Vehicle::new(p, road, y_seat, w)?.statistics()
}
