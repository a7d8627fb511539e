//! Every road against the formulas of docs/model.md ("The test roads"), typed in again here; its
//! rates and second derivatives against finite differences of what it returns; its continuity where
//! bumps begin and end; and its settings.

use std::f64::consts::PI;

use super::*;

fn road(name: RoadName) -> Road {
    Road::study(name)
}

/// (z0l, z0r) from the reference's formulas at the study's values.
fn reference_heights(name: RoadName, t: f64) -> (f64, f64) {
    let bump = |h: f64, length: f64, speed: f64, start: f64| {
        let duration = length / speed;
        if (start..start + duration).contains(&t) {
            h / 2.0 * (1.0 - (2.0 * PI * (t - start) / duration).cos())
        } else {
            0.0
        }
    };
    match name {
        RoadName::Sinusoidal => {
            let (h, omega) = (0.102, 2.0 * PI * 24.4 / 24.4);
            (h / 2.0 * ((omega * t).cos() - 1.0), h * ((omega * t).cos() - 1.0))
        }
        RoadName::Obstacle => (bump(0.058, 0.97, 8.33, 1.0), 0.0),
        RoadName::DoubleBump => {
            let period = 0.5 / 8.33;
            let start = |n: f64| 1.0 + (n - 1.0) * period;
            let b = |n: f64| bump(0.1, 0.5, 8.33, start(n));
            (b(1.0) + b(3.0), b(2.0) + b(4.0))
        }
    }
}

/// Times over the whole run and densely over every bump, edges excluded (checked separately).
fn sample_times(road: &Road) -> Vec<f64> {
    let mut times: Vec<f64> = (0..=4000).map(|i| road.duration() * f64::from(i) / 4000.0).collect();
    let edges = road.breakpoints();
    for pair in edges.windows(2) {
        times.extend((1..200).map(|i| pair[0] + (pair[1] - pair[0]) * f64::from(i) / 200.0));
    }
    times.retain(|t| edges.iter().all(|edge| (t - edge).abs() > 1e-5));
    times
}

fn peak(road: &Road, of: impl Fn(&RoadSample) -> [f64; 2]) -> f64 {
    sample_times(road).into_iter().flat_map(|t| of(&road.at(t))).fold(0.0, |m, v| m.max(v.abs()))
}

#[test]
fn run_lengths_are_the_studys() {
    assert_eq!(road(RoadName::Sinusoidal).duration(), 5.0);
    assert_eq!(road(RoadName::Obstacle).duration(), 4.0);
    assert_eq!(road(RoadName::DoubleBump).duration(), 5.0);
}

#[test]
fn heights_are_the_reference_formulas() {
    for name in RoadName::ALL {
        let road = road(name);
        for t in sample_times(&road) {
            let sample = road.at(t);
            let (left, right) = reference_heights(name, t);
            assert!((sample.left.height - left).abs() < 1e-15, "{name} left at t={t}");
            assert!((sample.right.height - right).abs() < 1e-15, "{name} right at t={t}");
        }
    }
}

#[test]
fn key_values_of_the_sinusoidal_road() {
    let road = road(RoadName::Sinusoidal);
    let at = |t| road.at(t);
    // Flat and at rest at t = 0; the trough (h under the left, 2h under the right) half a period on.
    assert_eq!((at(0.0).left.height, at(0.0).right.height, at(0.0).left.rate), (0.0, 0.0, 0.0));
    assert!((at(0.5).left.height + 0.102).abs() < 1e-15 && (at(0.5).right.height + 0.204).abs() < 1e-15);
    // At a quarter period the rate is extreme: −(h/2) ω and −h ω with ω = 2π rad/s.
    assert!((at(0.25).left.rate + 0.051 * 2.0 * PI).abs() < 1e-14);
    assert!((at(0.25).right.rate + 0.102 * 2.0 * PI).abs() < 1e-14);
    assert!((at(0.0).right.acceleration + 0.102 * 4.0 * PI * PI).abs() < 1e-13);
}

#[test]
fn key_values_of_the_obstacle() {
    let road = road(RoadName::Obstacle);
    let duration = 0.97 / 8.33;
    let top = road.at(1.0 + duration / 2.0);
    assert!((top.left.height - 0.058).abs() < 1e-15 && top.left.rate.abs() < 1e-12);
    let quarter = road.at(1.0 + duration / 4.0);
    assert!((quarter.left.height - 0.029).abs() < 1e-15);
    assert!((quarter.left.rate - 0.029 * 2.0 * PI / duration).abs() < 1e-12);
    for t in sample_times(&road) {
        assert_eq!(road.at(t).right, Profile::default(), "the right wheel stays on flat road, t={t}");
    }
    assert_eq!(road.at(0.999).left, Profile::default());
    assert_eq!(road.at(1.0 + duration + 1e-9).left, Profile::default());
    assert_eq!(road.breakpoints(), vec![1.0, 1.0 + duration]);
}

#[test]
fn key_values_of_the_double_bump() {
    let road = road(RoadName::DoubleBump);
    let period = 0.5 / 8.33;
    let middle = |n: f64| 1.0 + (n - 1.0) * period + period / 2.0;
    for (n, left_is_up) in [(1.0, true), (2.0, false), (3.0, true), (4.0, false)] {
        let sample = road.at(middle(n));
        let (up, flat) = if left_is_up { (sample.left, sample.right) } else { (sample.right, sample.left) };
        assert!((up.height - 0.1).abs() < 1e-15, "bump {n}");
        assert_eq!(flat.height, 0.0, "bump {n}: the other wheel is between its bumps");
    }
    assert_eq!(road.at(middle(5.0)), RoadSample::default(), "nothing after t_5");
    let edges: Vec<f64> = (1..=5).map(|n| 1.0 + f64::from(n - 1) * period).collect();
    let breakpoints = road.breakpoints();
    assert_eq!(breakpoints.len(), 5);
    for (got, expected) in breakpoints.iter().zip(&edges) {
        assert!((got - expected).abs() < 1e-15, "{breakpoints:?} vs {edges:?}");
    }
}

/// On every road, at every sample time and under each wheel, `derivative` of the profile against
/// the central difference of `value`, to 1e-6 of the derivative's peak.
fn assert_central_differences(value: fn(&Profile) -> f64, derivative: fn(&Profile) -> f64) {
    let delta = 1e-6;
    for name in RoadName::ALL {
        let road = road(name);
        let scale = peak(&road, |s| [derivative(&s.left), derivative(&s.right)]);
        for t in sample_times(&road) {
            let (before, after, now) = (road.at(t - delta), road.at(t + delta), road.at(t));
            for (wheel, b, a, n) in
                [("left", before.left, after.left, now.left), ("right", before.right, after.right, now.right)]
            {
                let difference = (value(&a) - value(&b)) / (2.0 * delta);
                assert!(
                    (difference - derivative(&n)).abs() < 1e-6 * scale,
                    "{name} {wheel} t={t}: {difference} vs {}",
                    derivative(&n)
                );
            }
        }
    }
}

#[test]
fn rates_are_central_differences_of_heights() {
    assert_central_differences(|p| p.height, |p| p.rate);
}

#[test]
fn second_derivatives_are_central_differences_of_rates() {
    assert_central_differences(|p| p.rate, |p| p.acceleration);
}

/// Height and rate are continuous where a bump begins and ends (the 1 − cos shape starts and ends
/// flat), and at the start of every run; only the second derivative may jump there.
#[test]
fn heights_and_rates_are_continuous_at_the_edges_and_at_the_start() {
    let epsilon = 1e-9;
    for name in RoadName::ALL {
        let road = road(name);
        let rate_scale = peak(&road, |s| [s.left.rate, s.right.rate]);
        let acceleration_scale = peak(&road, |s| [s.left.acceleration, s.right.acceleration]);
        let mut key_times = road.breakpoints();
        key_times.push(0.0);
        for t in key_times {
            let (before, after) = (road.at(t - epsilon), road.at(t + epsilon));
            for (wheel, b, a) in [("left", before.left, after.left), ("right", before.right, after.right)] {
                assert!((a.height - b.height).abs() <= 2.0 * epsilon * rate_scale, "{name} {wheel} height at {t}");
                assert!((a.rate - b.rate).abs() <= 2.0 * epsilon * acceleration_scale, "{name} {wheel} rate at {t}");
            }
        }
        let start = road.at(0.0);
        assert_eq!([start.left.height, start.right.height, start.left.rate, start.right.rate], [0.0; 4], "{name}");
    }
}

#[test]
fn a_setting_changes_the_road() {
    let mut obstacle = road(RoadName::Obstacle);
    obstacle.set("V", "4.165").unwrap();
    obstacle.set("t1", " 0.5 ").unwrap();
    // Half the speed: the bump lasts twice as long.
    assert_eq!(obstacle.breakpoints(), vec![0.5, 0.5 + 0.97 / 4.165]);
    obstacle.set("h", "-0.02").unwrap(); // a dip is a road too
    assert!(obstacle.at(0.5 + 0.97 / 4.165 / 2.0).left.height < 0.0);
    let mut sine = road(RoadName::Sinusoidal);
    sine.set("lambda", "12.2").unwrap();
    assert!((sine.at(0.25).left.height + 0.102).abs() < 1e-15, "2 Hz: trough at a quarter second");
    sine.set("duration", "2").unwrap();
    assert_eq!(sine.duration(), 2.0);
    let listed: Vec<(&str, f64)> = sine.settings().map(|s| (s.name, s.value)).collect();
    assert_eq!(listed, [("h", 0.102), ("lambda", 12.2), ("V", 24.4), ("duration", 2.0)]);
}

#[test]
fn settings_are_listed_with_units() {
    let listed: Vec<(&str, &str)> = road(RoadName::DoubleBump).settings().map(|s| (s.name, s.unit)).collect();
    assert_eq!(listed, [("h", "m"), ("L", "m"), ("V", "m/s"), ("t1", "s"), ("duration", "s")]);
    assert!(road(RoadName::Obstacle).has_setting("t1") && !road(RoadName::Sinusoidal).has_setting("t1"));
}

#[test]
fn bad_settings_are_refused_with_a_clear_message_and_change_nothing() {
    let cases = [
        (
            RoadName::Sinusoidal,
            "t1",
            "1",
            "the sinusoidal road has no setting \"t1\"; its settings are h, lambda, V, duration",
        ),
        (RoadName::Obstacle, "V", "fast", "obstacle.V = \"fast\" is not a number"),
        (
            RoadName::Obstacle,
            "V",
            "-8.33",
            "obstacle.V = -8.33 is refused: a speed must be a finite number > 0 and at most 1000 m/s",
        ),
        (
            RoadName::Obstacle,
            "V",
            "0",
            "obstacle.V = 0 is refused: a speed must be a finite number > 0 and at most 1000 m/s",
        ),
        (
            RoadName::DoubleBump,
            "L",
            "-0.5",
            "double_bump.L = -0.5 is refused: a length must be a finite number from 0.001 m to 1e6 m",
        ),
        (
            RoadName::Sinusoidal,
            "lambda",
            "0",
            "sinusoidal.lambda = 0 is refused: a length must be a finite number from 0.001 m to 1e6 m",
        ),
        (
            RoadName::DoubleBump,
            "h",
            "inf",
            "double_bump.h = inf is refused: a height must be a finite number within ±10 m",
        ),
        (
            RoadName::DoubleBump,
            "h",
            "NaN",
            "double_bump.h = NaN is refused: a height must be a finite number within ±10 m",
        ),
        (
            RoadName::Obstacle,
            "t1",
            "-1",
            "obstacle.t1 = -1 is refused: a start time must be a finite number from 0 to 1e9 s",
        ),
        // Beyond what can be computed: the curvature h (2πV/L)² and the times stay far inside f64.
        (
            RoadName::Sinusoidal,
            "h",
            "10.5",
            "sinusoidal.h = 10.5 is refused: a height must be a finite number within ±10 m",
        ),
        (
            RoadName::Sinusoidal,
            "V",
            "1e300",
            "sinusoidal.V = 1e300 is refused: a speed must be a finite number > 0 and at most 1000 m/s",
        ),
        (
            RoadName::Sinusoidal,
            "lambda",
            "1e-300",
            "sinusoidal.lambda = 1e-300 is refused: a length must be a finite number from 0.001 m to 1e6 m",
        ),
        (
            RoadName::Obstacle,
            "t1",
            "2e9",
            "obstacle.t1 = 2e9 is refused: a start time must be a finite number from 0 to 1e9 s",
        ),
        (
            RoadName::Obstacle,
            "duration",
            "0",
            "obstacle.duration = 0 is refused: a run length must be a finite number > 0 and at most 1e9 s",
        ),
    ];
    for (name, setting, text, message) in cases {
        let mut road = road(name);
        let error = road.set(setting, text).unwrap_err();
        assert_eq!(error.to_string(), message);
        assert_eq!(road, Road::study(name), "a refused setting leaves the road as it was");
    }
}

#[test]
fn a_value_is_set_as_its_text_would_be_and_changes_are_listed_against_the_study() {
    let mut by_value = road(RoadName::Obstacle);
    assert_eq!(by_value.changed_settings().count(), 0);
    by_value.set_value("V", 4.165).unwrap();
    by_value.set_value("t1", 1.0).unwrap();
    let mut by_text = road(RoadName::Obstacle);
    by_text.set("V", "4.165").unwrap();
    assert_eq!(by_value, by_text);
    let changed: Vec<(&str, f64, f64)> = by_value.changed_settings().map(|(s, was)| (s.name, s.value, was)).collect();
    assert_eq!(changed, [("V", 4.165, 8.33)]);
    assert_eq!(by_value.set_value("L", -1.0).unwrap_err().to_string(), by_text.set("L", "-1").unwrap_err().to_string());
    assert_eq!(by_value.set_value("x", 1.0).unwrap_err().to_string(), by_text.set("x", "1").unwrap_err().to_string());
    assert_eq!(by_value, by_text, "a refused value leaves the road as it was");
}

#[test]
fn road_names_round_trip() {
    for name in RoadName::ALL {
        assert_eq!(RoadName::parse(name.as_str()), Some(name));
    }
    assert_eq!(RoadName::parse("double-bump"), None);
}
