//! Which road the FMU drives, built from its settings: one of the study's three roads, or an ISO 8608
//! random road faded in from flat. Pure Rust on the `roads` library, knowing nothing of FMI.

use std::f64::consts::PI;

use roads::iso8608::{Iso8608Road, Iso8608Settings, RoadClass};
use roads::{Profile, Road, RoadName, RoadSample};

/// Everything that selects and shapes the road, named as the FMU's parameters.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RoadSettings {
    /// 1 = sinusoidal, 2 = obstacle, 3 = double bump, 4 = ISO 8608 random road.
    pub road: i32,
    pub speed: f64,
    pub sinusoid_h: f64,
    pub sinusoid_lambda: f64,
    pub obstacle_h: f64,
    pub obstacle_l: f64,
    pub obstacle_t1: f64,
    pub bumps_h: f64,
    pub bumps_l: f64,
    pub bumps_t1: f64,
    /// 1 = A … 8 = H.
    pub iso_class: i32,
    pub iso_seed: i32,
    pub iso_rho: f64,
    pub iso_fade_in: f64,
}

/// A road ready to be sampled at any time.
#[derive(Clone, Debug, PartialEq)]
pub enum SelectedRoad {
    Study(Road),
    Random { road: Iso8608Road, fade_in: FadeIn },
}

impl SelectedRoad {
    /// The road the settings describe, or why they describe none.
    pub fn new(settings: &RoadSettings) -> Result<Self, String> {
        let study = |name: RoadName, values: &[(&str, f64)]| {
            let mut road = Road::study(name);
            for &(setting, value) in values {
                road.set_value(setting, value).map_err(|e| e.to_string())?;
            }
            Ok(Self::Study(road))
        };
        let s = settings;
        match s.road {
            1 => study(RoadName::Sinusoidal, &[("h", s.sinusoid_h), ("lambda", s.sinusoid_lambda), ("V", s.speed)]),
            2 => study(
                RoadName::Obstacle,
                &[("h", s.obstacle_h), ("L", s.obstacle_l), ("t1", s.obstacle_t1), ("V", s.speed)],
            ),
            3 => study(RoadName::DoubleBump, &[("h", s.bumps_h), ("L", s.bumps_l), ("t1", s.bumps_t1), ("V", s.speed)]),
            4 => {
                let class = usize::try_from(s.iso_class - 1)
                    .ok()
                    .and_then(|i| RoadClass::ALL.get(i).copied())
                    .ok_or_else(|| format!("iso_class = {} is refused: the classes are 1 (A) to 8 (H)", s.iso_class))?;
                let seed = u64::try_from(s.iso_seed).map_err(|_| format!("iso_seed = {} must be >= 0", s.iso_seed))?;
                let mut iso = Iso8608Settings::new(class, s.speed, seed);
                iso.coherence = s.iso_rho;
                let road = Iso8608Road::new(&iso).map_err(|e| e.to_string())?;
                Ok(Self::Random { road, fade_in: FadeIn::new(s.iso_fade_in, s.speed)? })
            }
            other => Err(format!("road = {other} is refused: 1 sinusoidal, 2 obstacle, 3 double bump, 4 ISO 8608")),
        }
    }

    /// The road under both wheels at time t.
    pub fn at(&self, t: f64) -> RoadSample {
        match self {
            Self::Study(road) => road.at(t),
            Self::Random { road, fade_in } => fade_in.apply(t, road.at(t)),
        }
    }
}

/// A (1 − cos) taper w(t) from 0 at t = 0 to 1 at t = T = length/V, which starts a random road from
/// flat and at rest, as the study's roads start: a vehicle in static equilibrium stays there until
/// the road rises, instead of being hit by a step at t = 0. Before t = 0 the road is flat.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FadeIn {
    /// T, s; zero for no taper.
    duration: f64,
}

impl FadeIn {
    pub fn new(length: f64, speed: f64) -> Result<Self, String> {
        // Zero for none; else a length the taper's curvature (π V / length)² stays computable for.
        if !(length == 0.0 || (roads::MIN_LENGTH..=roads::MAX_LENGTH).contains(&length)) {
            return Err(format!(
                "iso_fade_in = {} is refused: a length must be 0 (no taper) or from 0.001 m to 1e6 m",
                roads::Number(length)
            ));
        }
        Ok(Self { duration: length / speed })
    }

    /// w, dw/dt and d²w/dt² at t.
    fn weight(&self, t: f64) -> (f64, f64, f64) {
        let big_t = self.duration;
        if t >= big_t {
            return (1.0, 0.0, 0.0);
        }
        if t < 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let omega = PI / big_t;
        let (sin, cos) = (omega * t).sin_cos();
        (0.5 * (1.0 - cos), 0.5 * omega * sin, 0.5 * omega * omega * cos)
    }

    /// The tapered road w·z, with its derivatives by the product rule.
    pub fn apply(&self, t: f64, sample: RoadSample) -> RoadSample {
        let (w, dw, ddw) = self.weight(t);
        let taper = |p: Profile| Profile {
            height: w * p.height,
            rate: w * p.rate + dw * p.height,
            acceleration: w * p.acceleration + 2.0 * dw * p.rate + ddw * p.height,
        };
        RoadSample { left: taper(sample.left), right: taper(sample.right) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn defaults() -> RoadSettings {
        RoadSettings {
            road: 1,
            speed: 24.4,
            sinusoid_h: 0.102,
            sinusoid_lambda: 24.4,
            obstacle_h: 0.058,
            obstacle_l: 0.97,
            obstacle_t1: 1.0,
            bumps_h: 0.1,
            bumps_l: 0.5,
            bumps_t1: 1.0,
            iso_class: 3,
            iso_seed: 1,
            iso_rho: 0.0,
            iso_fade_in: 10.0,
        }
    }

    #[test]
    fn the_study_roads_are_the_road_librarys_with_the_studys_settings() {
        let sinusoid = SelectedRoad::new(&defaults()).unwrap();
        assert_eq!(sinusoid, SelectedRoad::Study(Road::study(RoadName::Sinusoidal)));
        let obstacle = SelectedRoad::new(&RoadSettings { road: 2, speed: 8.33, ..defaults() }).unwrap();
        assert_eq!(obstacle, SelectedRoad::Study(Road::study(RoadName::Obstacle)));
        let bumps = SelectedRoad::new(&RoadSettings { road: 3, speed: 8.33, ..defaults() }).unwrap();
        assert_eq!(bumps, SelectedRoad::Study(Road::study(RoadName::DoubleBump)));
    }

    #[test]
    fn bad_settings_are_refused_with_the_parameters_name() {
        let refused = |settings: RoadSettings| SelectedRoad::new(&settings).unwrap_err();
        assert!(refused(RoadSettings { road: 5, ..defaults() }).contains("road = 5"));
        assert!(refused(RoadSettings { speed: 0.0, ..defaults() }).contains("V = 0"));
        assert!(refused(RoadSettings { road: 2, obstacle_l: -1.0, ..defaults() }).contains("L = -1"));
        assert!(refused(RoadSettings { road: 4, iso_class: 9, ..defaults() }).contains("iso_class = 9"));
        assert!(refused(RoadSettings { road: 4, iso_rho: 1.5, ..defaults() }).contains("1.5"));
        assert!(refused(RoadSettings { road: 4, iso_fade_in: f64::NAN, ..defaults() }).contains("iso_fade_in"));
        // Settings of the roads not chosen are not looked at.
        assert!(SelectedRoad::new(&RoadSettings { iso_class: 0, obstacle_h: f64::NAN, ..defaults() }).is_ok());
    }

    #[test]
    fn a_random_road_starts_flat_and_at_rest_and_is_the_iso_road_after_the_fade_in() {
        let settings = RoadSettings { road: 4, iso_fade_in: 12.2, ..defaults() };
        let road = SelectedRoad::new(&settings).unwrap();
        let SelectedRoad::Random { road: iso, .. } = &road else { panic!("not random: {road:?}") };
        let start = road.at(0.0);
        assert_eq!((start.left.height, start.left.rate, start.right.height, start.right.rate), (0.0, 0.0, 0.0, 0.0));
        assert_eq!(road.at(-1.0), RoadSample::default());
        for t in [0.5, 0.7, 3.0] {
            assert_eq!(road.at(t), iso.at(t), "at t = {t}, after the 0.5 s fade-in");
        }
        let untapered = SelectedRoad::new(&RoadSettings { iso_fade_in: 0.0, ..settings }).unwrap();
        assert_eq!(untapered.at(0.0), iso.at(0.0));
    }

    /// The taper's rate and acceleration are the derivatives of its height and rate: central
    /// differences agree to their truncation error, inside the fade-in where the product rule works.
    #[test]
    fn the_tapered_rates_are_the_derivatives_of_the_tapered_heights() {
        let road = SelectedRoad::new(&RoadSettings { road: 4, iso_class: 5, iso_fade_in: 20.0, ..defaults() }).unwrap();
        let dt = 1e-6;
        for t in [0.05, 0.2, 0.4, 0.6, 0.8] {
            let (before, now, after) = (road.at(t - dt), road.at(t), road.at(t + dt));
            for side in [|s: &RoadSample| s.left, |s: &RoadSample| s.right] {
                let rate = (side(&after).height - side(&before).height) / (2.0 * dt);
                let acceleration = (side(&after).rate - side(&before).rate) / (2.0 * dt);
                let p = side(&now);
                assert!((rate - p.rate).abs() <= 1e-6 * p.rate.abs().max(1e-3), "t = {t}: {rate} vs {}", p.rate);
                assert!(
                    (acceleration - p.acceleration).abs() <= 1e-5 * p.acceleration.abs().max(1e-2),
                    "t = {t}: {acceleration} vs {}",
                    p.acceleration
                );
            }
        }
    }
}
