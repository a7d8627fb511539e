//! The exact steps against closed-form solutions of a mass on a spring, and the cache.

use nalgebra::{Matrix2, SMatrix, Vector1, Vector2};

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
        let step = Discretization::new::<4>(&a, &b, h).unwrap().step_held(&Vector2::new(x0, v0), &Vector1::new(u));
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
        let exact = Discretization::new::<4>(&a, &b, h).unwrap();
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
        let long = Discretization::new::<7>(&a, &b, h).unwrap().step_held(&x0, &u);
        let short = Discretization::new::<7>(&a, &b, h / 10.0).unwrap();
        let many = (0..10).fold(x0, |x, _| short.step_held(&x, &u));
        assert!((long - many).norm() <= 1e-12 * many.norm(), "h = {h}");
    }
}

#[test]
fn the_cache_serves_the_same_matrices_and_keeps_four_step_sizes() {
    let (a, b) = oscillator(3.0, 0.1);
    let (other_a, other_b) = oscillator(4.0, 0.1);
    let mut cache = DiscretizationCache::<2, 1, 4>::default();
    let first = cache.get(&a, &b, 1e-3).unwrap().clone();
    assert_eq!(first, Discretization::new::<4>(&a, &b, 1e-3).unwrap());
    for h in [2e-3, 3e-3, 4e-3] {
        cache.get(&a, &b, h).unwrap();
    }
    // Keyed by the step size alone: a hit returns what was computed, even for another system.
    assert_eq!(cache.get(&other_a, &other_b, 1e-3).unwrap(), &first, "still cached after three other sizes");
    cache.get(&a, &b, 5e-3).unwrap(); // a fifth size replaces the oldest, 1e-3
    let recomputed = cache.get(&other_a, &other_b, 1e-3).unwrap();
    assert_eq!(recomputed, &Discretization::new::<4>(&other_a, &other_b, 1e-3).unwrap());
    assert_ne!(recomputed, &first);
}

/// Matrices that would make the exponential square without end (an infinite or NaN norm), or whose
/// exponential leaves f64, are refused: the call returns, with the reason.
#[test]
fn what_cannot_be_exponentiated_is_refused_not_looped_over() {
    let (a, b) = oscillator(3.0, 0.1);
    let huge_b = b * 1e300;
    for (a, b, h) in [(a, huge_b, 1e10), (a * f64::INFINITY, b, 1e-3), (a, b * f64::NAN, 1e-3), (a, b, 1e40)] {
        assert!(matches!(Discretization::new::<4>(&a, &b, h), Err(ExactStepError::TooStiff { .. })), "{a} {b} {h}");
    }
    // An unstable system over a long step: the exponential itself leaves f64.
    let unstable = Matrix2::new(0.0, 1.0, 1.0, 0.0);
    assert_eq!(Discretization::new::<4>(&unstable, &b, 1e3), Err(ExactStepError::Overflow));
    let mut cache = DiscretizationCache::<2, 1, 4>::default();
    assert!(cache.get(&unstable, &b, 1e3).is_err());
    assert!(cache.get(&a, &b, 1e-3).is_ok(), "a refusal leaves the cache usable");
}
