//! The exact steps against closed-form solutions of a mass on a spring, and the cache.

use nalgebra::{Matrix2, SMatrix, SVector, Vector1, Vector2};

use super::*;

/// ẍ = −ω²(x − u) − 2ζω ẋ: a mass on a spring whose foot follows u, as x' = A x + B u.
fn oscillator(omega: f64, zeta: f64) -> (Matrix2<f64>, SMatrix<f64, 2, 1>) {
    (Matrix2::new(0.0, 1.0, -omega * omega, -2.0 * zeta * omega), SMatrix::<f64, 2, 1>::new(0.0, omega * omega))
}

fn close(a: &Vector2<f64>, b: &Vector2<f64>, tolerance: f64) -> bool {
    (a - b).amax() <= tolerance * b.amax().max(1.0)
}

#[test]
fn a_held_input_gives_the_damped_closed_form() {
    let (omega, zeta) = (2.0 * std::f64::consts::PI * 1.3, 0.2);
    let (a, b) = oscillator(omega, zeta);
    let (x0, v0, u) = (0.03, -0.4, 0.1);
    let omega_d = omega * (1.0 - zeta * zeta).sqrt();
    for h in [1e-4, 0.01, 0.3, 2.0] {
        let y0 = x0 - u;
        let (decay, (s, c)) = ((-zeta * omega * h).exp(), (omega_d * h).sin_cos());
        let k = (v0 + zeta * omega * y0) / omega_d;
        let x = u + decay * (y0 * c + k * s);
        let v = decay * ((-zeta * omega) * (y0 * c + k * s) + (-y0 * omega_d * s + k * omega_d * c));
        let step = Discretization::new::<5>(&a, &b, &Vector2::zeros(), h)
            .unwrap()
            .step_held(&Vector2::new(x0, v0), &Vector1::new(u));
        assert!(close(&step, &Vector2::new(x, v), 1e-13), "h = {h}: {step} against {x}, {v}");
    }
}

#[test]
fn a_ramped_input_gives_the_undamped_closed_form() {
    let omega = 5.0;
    let (a, b) = oscillator(omega, 0.0);
    let (x0, v0, u0, slope) = (0.02, 0.3, -0.05, 0.7);
    for h in [1e-3, 0.1, 1.7] {
        // x = u0 + slope t + (x0 − u0) cos ωt + (v0 − slope)/ω sin ωt.
        let (s, c) = (omega * h).sin_cos();
        let x = u0 + slope * h + (x0 - u0) * c + (v0 - slope) / omega * s;
        let v = slope - (x0 - u0) * omega * s + (v0 - slope) * c;
        let exact = Discretization::new::<5>(&a, &b, &Vector2::zeros(), h).unwrap();
        let step = exact.step(&Vector2::new(x0, v0), &Vector1::new(u0), &Vector1::new(slope));
        assert!(close(&step, &Vector2::new(x, v), 1e-13), "h = {h}: {step} against {x}, {v}");
    }
}

#[test]
fn one_long_step_equals_many_short_ones_for_any_size_of_system() {
    let a = SMatrix::<f64, 3, 3>::new(-0.5, 1.0, 0.0, -2.0, -0.1, 0.3, 0.0, 0.4, -1.2);
    let b = SMatrix::<f64, 3, 2>::new(1.0, 0.0, 0.0, 0.5, 0.2, -0.3);
    let (x0, u) = (SVector::<f64, 3>::new(0.1, -0.2, 0.05), SVector::<f64, 2>::new(0.3, -0.1));
    for h in [1e-6, 1e-2, 1.0, 10.0] {
        let e = SVector::<f64, 3>::new(0.7, 0.0, -0.2);
        let long = Discretization::new::<8>(&a, &b, &e, h).unwrap().step_held(&x0, &u);
        let short = Discretization::new::<8>(&a, &b, &e, h / 10.0).unwrap();
        let many = (0..10).fold(x0, |x, _| short.step_held(&x, &u));
        assert!((long - many).norm() <= 1e-12 * many.norm(), "h = {h}");
    }
}

/// ẍ = g with a constant g and no input: the constant term alone gives x0 + v0 h + g h²/2, and it
/// adds to an input's response (a spring's foot held at u).
#[test]
fn a_constant_term_gives_the_free_fall_and_adds_to_the_input_response() {
    let (a, b) = (Matrix2::new(0.0, 1.0, 0.0, 0.0), SMatrix::<f64, 2, 1>::zeros());
    let (x0, v0, g) = (0.3, -2.0, -9.81);
    for h in [1e-3, 0.5, 4.0] {
        let step = Discretization::new::<5>(&a, &b, &Vector2::new(0.0, g), h).unwrap();
        let x = step.step_held(&Vector2::new(x0, v0), &Vector1::zeros());
        assert!(close(&x, &Vector2::new(x0 + v0 * h + g * h * h / 2.0, v0 + g * h), 1e-14), "h = {h}: {x}");
    }
    let (a, b) = oscillator(4.0, 0.3);
    let e = Vector2::new(0.0, -2.5);
    let (x0, u, slope) = (Vector2::new(0.01, 0.2), Vector1::new(0.05), Vector1::new(-0.4));
    let with = Discretization::new::<5>(&a, &b, &e, 0.2).unwrap();
    let without = Discretization::new::<5>(&a, &b, &Vector2::zeros(), 0.2).unwrap();
    // e = B·(−2.5/ω²): the same as an extra held input of that size.
    let shifted = without.step(&x0, &(u + Vector1::new(-2.5 / 16.0)), &slope);
    assert!(close(&with.step(&x0, &u, &slope), &shifted, 1e-14));
}

#[test]
fn the_cache_serves_the_same_matrices_by_system_and_step_size() {
    let (a, b) = oscillator(3.0, 0.1);
    let (other_a, other_b) = oscillator(4.0, 0.1);
    let zero = Vector2::zeros();
    let mut cache = DiscretizationCache::<2, 1, 5>::default();
    let first = cache.get(0, (&a, &b, &zero), 1e-3).unwrap().clone();
    assert_eq!(first, Discretization::new::<5>(&a, &b, &zero, 1e-3).unwrap());
    let other = cache.get(1, (&other_a, &other_b, &zero), 1e-3).unwrap().clone();
    assert_eq!(other, Discretization::new::<5>(&other_a, &other_b, &zero, 1e-3).unwrap());
    for h in [2e-3, 3e-3, 4e-3, 5e-3, 6e-3, 7e-3] {
        cache.get(0, (&a, &b, &zero), h).unwrap();
    }
    // Keyed by system and step size alone: a hit returns what was computed for that key.
    assert_eq!(cache.get(0, (&other_a, &other_b, &zero), 1e-3).unwrap(), &first, "still cached after seven others");
    assert_eq!(cache.get(1, (&a, &b, &zero), 1e-3).unwrap(), &other);
    cache.get(0, (&a, &b, &zero), 8e-3).unwrap(); // a ninth key replaces the oldest, (0, 1e-3)
    let recomputed = cache.get(0, (&other_a, &other_b, &zero), 1e-3).unwrap();
    assert_eq!(recomputed, &Discretization::new::<5>(&other_a, &other_b, &zero, 1e-3).unwrap());
    assert_ne!(recomputed, &first);
}

/// Matrices that would make the exponential square without end (an infinite or NaN norm), or whose
/// exponential leaves f64, are refused: the call returns, with the reason.
#[test]
fn what_cannot_be_exponentiated_is_refused_not_looped_over() {
    let (a, b) = oscillator(3.0, 0.1);
    let huge_b = b * 1e300;
    for (a, b, h) in [(a, huge_b, 1e10), (a * f64::INFINITY, b, 1e-3), (a, b * f64::NAN, 1e-3), (a, b, 1e40)] {
        let refused = Discretization::new::<5>(&a, &b, &Vector2::zeros(), h);
        assert!(matches!(refused, Err(ExactStepError::TooStiff { .. })), "{a} {b} {h}");
    }
    // An unstable system over a long step: the exponential itself leaves f64.
    let unstable = Matrix2::new(0.0, 1.0, 1.0, 0.0);
    assert_eq!(Discretization::new::<5>(&unstable, &b, &Vector2::zeros(), 1e3), Err(ExactStepError::Overflow));
    let mut cache = DiscretizationCache::<2, 1, 5>::default();
    let zero = Vector2::zeros();
    assert!(cache.get(0, (&unstable, &b, &zero), 1e3).is_err());
    assert!(cache.get(0, (&a, &b, &zero), 1e-3).is_ok(), "a refusal leaves the cache usable");
}
