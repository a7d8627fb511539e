//! Random roads of the ISO 8608 classes A to H: a stationary random road height under the left and
//! the right tyre, built by harmonic superposition, reproducible from a seed, with its first and
//! second time derivatives computed analytically.
//!
//! ISO 8608:2016 ("Mechanical vibration — Road surface profiles — Reporting of measured data",
//! Table of road classes, displacement PSD) describes a road track by its displacement power
//! spectral density over the spatial frequency n (cycles/m):
//!
//! G_d(n) = G_d(n_0) (n / n_0)^(−w), n_0 = 0.1 cycles/m, w = 2,
//!
//! with G_d(n_0), the geometric mean of each class's range, 16·10⁻⁶ m³ for class A and four times
//! more for each class after it (A 16, B 64, C 256, D 1024, E 4096, F 16384, G 65536, H 262144, all
//! ·10⁻⁶ m³): each class has twice the RMS height of the one before it. The band over which ISO 8608
//! defines the spectrum is 0.011 ≤ n ≤ 2.83 cycles/m, the default here.
//!
//! The height of one track at the distance x along the road is
//!
//! h(x) = Σ_i a_i cos(2π n_i x + φ_i), a_i = sqrt(2 G_d(n_i) Δn_i),
//!
//! with the phases φ_i uniform in [0, 2π) from a seeded generator, so its variance over a long run
//! is Σ_i G_d(n_i) Δn_i ≈ ∫ G_d dn over the band. The vehicle drives at the speed V from x = 0 at
//! t = 0, x = V t, so the rate is V dh/dx and the acceleration V² d²h/dx².
//!
//! The right track is ρ · (the left track) + sqrt(1 − ρ²) · (an independent track of the same
//! class, with phases of its own), so ρ = 1 gives identical tracks and ρ = 0 independent ones. Its
//! coherence with the left track is ρ² at every spatial frequency: a simplification, since on real
//! roads the tracks are coherent at long wavelengths and independent at short ones.
//!
//! Unlike the study's roads, a random road does not start flat: the height at t = 0 is a sample of
//! the random road like any other.

use libm::{cos, pow, sin, sincos};
use std::f64::consts::PI;
use std::fmt;

use crate::{Profile, RoadSample};

#[cfg(test)]
#[path = "iso8608_tests.rs"]
mod tests;

/// n_0, the reference spatial frequency of ISO 8608, cycles/m.
pub const REFERENCE_FREQUENCY: f64 = 0.1;
/// w, the exponent of ISO 8608's displacement PSD.
pub const WAVINESS: f64 = 2.0;
/// ISO 8608's band of spatial frequencies, cycles/m: the default band of a generated road.
pub const ISO_BAND: (f64, f64) = (0.011, 2.83);
/// The default number of harmonics of a track.
pub const DEFAULT_COMPONENTS: usize = 512;

/// A road class of ISO 8608, from A (very good) to H (very poor).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RoadClass {
    A,
    B,
    C,
    D,
    E,
    F,
    G,
    H,
}

impl RoadClass {
    pub const ALL: [Self; 8] = [Self::A, Self::B, Self::C, Self::D, Self::E, Self::F, Self::G, Self::H];

    /// The class's letter.
    pub fn letter(self) -> char {
        b"ABCDEFGH"[self as usize] as char
    }

    /// The class from its letter, upper or lower case.
    pub fn parse(text: &str) -> Result<Self, Iso8608Error> {
        let letter = text.trim().to_ascii_uppercase();
        Self::ALL
            .into_iter()
            .find(|class| letter.len() == 1 && letter.starts_with(class.letter()))
            .ok_or_else(|| Iso8608Error::UnknownClass(text.to_string()))
    }

    /// G_d(n_0), m³: the geometric mean of the class's range in ISO 8608:2016, 16·10⁻⁶ m³ for class A
    /// and four times the class before for every other.
    pub fn reference_psd(self) -> f64 {
        16e-6 * 4f64.powi(self as i32)
    }

    /// G_d(n), m³, at the spatial frequency n > 0, cycles/m.
    pub fn displacement_psd(self, n: f64) -> f64 {
        self.reference_psd() * pow(n / REFERENCE_FREQUENCY, -WAVINESS)
    }

    /// ∫ G_d dn from n_1 to n_2, m²: the variance of a track restricted to that band, in closed form
    /// for w = 2, G_d(n_0) n_0² (1/n_1 − 1/n_2).
    pub fn band_variance(self, n1: f64, n2: f64) -> f64 {
        self.reference_psd() * REFERENCE_FREQUENCY * REFERENCE_FREQUENCY * (1.0 / n1 - 1.0 / n2)
    }
}

impl fmt::Display for RoadClass {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{}", self.letter())
    }
}

/// How the spatial frequencies of the harmonics are spread over the band.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spacing {
    /// Bins of equal ratio n_(k+1)/n_k (the default): the same resolution in every octave, where
    /// ISO 8608's spectrum lives (it falls by 10⁵ over the band) — with linear bins most harmonics
    /// would carry almost nothing and the longest waves, which carry most of the height, would be
    /// few and coarse.
    Logarithmic,
    /// Bins of equal width Δn.
    Linear,
}

/// What a random road is made of. Build one with [`Iso8608Settings::new`], change the fields, then
/// [`Iso8608Road::new`] checks them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Iso8608Settings {
    pub class: RoadClass,
    /// V, the vehicle's speed, m/s: > 0 and at most [`crate::MAX_SPEED`].
    pub speed: f64,
    /// ρ in [0, 1], how much the right track follows the left.
    pub coherence: f64,
    /// The band of spatial frequencies (n_1, n_2), cycles/m: finite, 0 < n_1 < n_2.
    pub band: (f64, f64),
    /// N ≥ 1, the number of harmonics of each track.
    pub components: usize,
    pub spacing: Spacing,
    /// The same seed makes the same road.
    pub seed: u64,
}

impl Iso8608Settings {
    /// A road of `class` at `speed` from `seed`, with ISO 8608's band, 512 log-spaced harmonics and
    /// independent tracks (ρ = 0).
    pub fn new(class: RoadClass, speed: f64, seed: u64) -> Self {
        Self {
            class,
            speed,
            coherence: 0.0,
            band: ISO_BAND,
            components: DEFAULT_COMPONENTS,
            spacing: Spacing::Logarithmic,
            seed,
        }
    }

    /// The rules for the speed, coherence, band and components, as [`Iso8608Road::new`] applies them.
    pub fn check(&self) -> Result<(), Iso8608Error> {
        // The speed rule of every road, and its words.
        crate::Dimension::Speed.check(self.speed).map_err(|rule| Iso8608Error::Speed(self.speed, rule))?;
        if !(0.0..=1.0).contains(&self.coherence) {
            return Err(Iso8608Error::Coherence(self.coherence));
        }
        let (low, high) = self.band;
        if !(low.is_finite() && high.is_finite() && low > 0.0 && low < high) {
            return Err(Iso8608Error::Band { low, high });
        }
        if self.components == 0 {
            return Err(Iso8608Error::NoComponents);
        }
        Ok(())
    }
}

/// Why a random road was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum Iso8608Error {
    UnknownClass(String),
    /// The speed, and the rule it breaks.
    Speed(f64, &'static str),
    Coherence(f64),
    Band {
        low: f64,
        high: f64,
    },
    NoComponents,
}

impl fmt::Display for Iso8608Error {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Self::UnknownClass(text) => {
                write!(f, "\"{text}\" is not an ISO 8608 road class; the classes are A, B, C, D, E, F, G, H")
            }
            Self::Speed(value, rule) => write!(f, "V = {} is refused: {rule}", crate::Number(*value)),
            Self::Coherence(value) => write!(f, "rho = {value} is refused: a coherence must be a number in [0, 1]"),
            Self::Band { low, high } => write!(
                f,
                "the band [{low}, {high}] cycles/m is refused: it must be finite with 0 < lowest < highest frequency"
            ),
            Self::NoComponents => f.write_str("N = 0 is refused: a road needs at least one harmonic"),
        }
    }
}

impl std::error::Error for Iso8608Error {}

/// splitmix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators", 2014; the
/// reference code is Vigna's splitmix64.c): a tiny, well-mixed generator, written here rather than
/// taken as a dependency, and fixed, so that a seed makes the same road on every machine and version
/// (and the same cases in the tests that draw theirs from it).
pub struct SplitMix64(u64);

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A number uniform in [0, 1), from the top 53 bits.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A phase uniform in [0, 2π).
    fn phase(&mut self) -> f64 {
        self.unit() * 2.0 * PI
    }
}

/// One harmonic of both tracks: the height of a track is Re(c e^(ikx)) with k = 2πn.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Harmonic {
    /// k = 2π n, rad/m.
    wavenumber: f64,
    /// c = a e^(iφ) of the left track, (re, im), m.
    left: (f64, f64),
    /// ρ c + sqrt(1 − ρ²) c' of the right track, c' the independent track's, m.
    right: (f64, f64),
}

/// A random road of an ISO 8608 class under both wheels.
#[derive(Clone, Debug, PartialEq)]
pub struct Iso8608Road {
    settings: Iso8608Settings,
    harmonics: Vec<Harmonic>,
}

impl Iso8608Road {
    /// The road the settings describe, or why they do not make one.
    ///
    /// The band is cut into N bins (edges spaced as `spacing` says), each one harmonic at n_i, the
    /// geometric centre sqrt(e_k e_(k+1)) of its bin [e_k, e_(k+1)], of width Δn_i: for w = 2 this
    /// makes G_d(n_i) Δn_i exactly the bin's ∫ G_d dn, G_d(n_0) n_0² (1/e_k − 1/e_(k+1)), so the
    /// track's variance is exactly ∫ G_d dn over the band whatever N. The left track takes the first
    /// N phases of the generator, the independent part of the right track the next N.
    pub fn new(settings: &Iso8608Settings) -> Result<Self, Iso8608Error> {
        settings.check()?;
        let (low, high) = settings.band;
        let count = settings.components;
        let edge = |k: usize| {
            let fraction = k as f64 / count as f64;
            match settings.spacing {
                Spacing::Logarithmic => low * pow(high / low, fraction),
                Spacing::Linear => low + (high - low) * fraction,
            }
        };
        let mut random = SplitMix64::new(settings.seed);
        let left_phases: Vec<f64> = (0..count).map(|_| random.phase()).collect();
        let other_phases: Vec<f64> = (0..count).map(|_| random.phase()).collect();
        let rho = settings.coherence;
        let other_weight = (1.0 - rho * rho).sqrt();
        let harmonics = (0..count)
            .map(|k| {
                let (from, to) = (edge(k), edge(k + 1));
                let n = (from * to).sqrt();
                let amplitude = (2.0 * settings.class.displacement_psd(n) * (to - from)).sqrt();
                let polar = |phase: f64| (amplitude * cos(phase), amplitude * sin(phase));
                let (left, other) = (polar(left_phases[k]), polar(other_phases[k]));
                Harmonic {
                    wavenumber: 2.0 * PI * n,
                    left,
                    right: (rho * left.0 + other_weight * other.0, rho * left.1 + other_weight * other.1),
                }
            })
            .collect();
        Ok(Self { settings: *settings, harmonics })
    }

    pub fn settings(&self) -> &Iso8608Settings {
        &self.settings
    }

    /// ∫ G_d dn over the band, m²: the variance of the left track over a long run (and the expected
    /// variance of the right track).
    pub fn expected_variance(&self) -> f64 {
        self.settings.class.band_variance(self.settings.band.0, self.settings.band.1)
    }

    /// The road under both wheels at time t, x = V t.
    pub fn at(&self, t: f64) -> RoadSample {
        let x = self.settings.speed * t;
        let mut sums = Sums::default();
        for harmonic in &self.harmonics {
            let (sin, cos) = sincos(harmonic.wavenumber * x);
            sums.add(harmonic, (cos, sin));
        }
        sums.sample(self.settings.speed)
    }
}

/// Σ Re(c e^(ikx)), Σ k Im(c e^(ikx)) and Σ k² Re(c e^(ikx)) for each track.
#[derive(Default)]
struct Sums {
    left: [f64; 3],
    right: [f64; 3],
}

impl Sums {
    /// Straight-line code, inlined even in debug builds, where the statistical tests run it ~10⁸ times.
    #[inline(always)]
    fn add(&mut self, harmonic: &Harmonic, (cos, sin): (f64, f64)) {
        let k = harmonic.wavenumber;
        let (left_re, left_im) =
            (harmonic.left.0 * cos - harmonic.left.1 * sin, harmonic.left.0 * sin + harmonic.left.1 * cos);
        let (right_re, right_im) =
            (harmonic.right.0 * cos - harmonic.right.1 * sin, harmonic.right.0 * sin + harmonic.right.1 * cos);
        self.left[0] += left_re;
        self.left[1] += k * left_im;
        self.left[2] += k * k * left_re;
        self.right[0] += right_re;
        self.right[1] += k * right_im;
        self.right[2] += k * k * right_re;
    }

    /// h = Σ Re(c e^(ikx)); dh/dt = V dh/dx = −V Σ k Im(c e^(ikx)); d²h/dt² = −V² Σ k² Re(c e^(ikx)).
    fn sample(&self, speed: f64) -> RoadSample {
        let profile = |sums: &[f64; 3]| Profile {
            height: sums[0],
            rate: -speed * sums[1],
            acceleration: -speed * speed * sums[2],
        };
        RoadSample { left: profile(&self.left), right: profile(&self.right) }
    }
}
