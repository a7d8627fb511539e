//! The skyhook law, pure Rust, knowing nothing of FMI: a damper to an inertial ("sky") reference at
//! each spring of the half vehicle, realised by the actuator there and limited by its force.
//!
//! At the spring at y = ±d the body moves up at v = ż_v ± d·θ̇_v (small angles), so the ideal force
//! is −c_sky·v, and the actuator gives it clamped to [−F_max, F_max].

use std::fmt;

/// The controller's parameters (`Default`: all zero, which [`Skyhook::validate`] refuses until they
/// are set).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Skyhook {
    /// Damping to the sky per side, N·s/m.
    pub c_sky: f64,
    /// Half the distance between the actuators, m.
    pub d: f64,
    /// The largest force of each actuator, N.
    pub f_max: f64,
}

/// The body's motion the law reads.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyRates {
    /// Heave velocity ż_v, m/s.
    pub zv_dot: f64,
    /// Roll rate θ̇_v, rad/s.
    pub theta_v_dot: f64,
}

/// The two actuator forces, left (y = +d) and right (y = −d), positive pushing the body up.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Forces {
    pub left: f64,
    pub right: f64,
}

/// A parameter set the law refuses, naming the parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InvalidParameter {
    pub name: &'static str,
    pub value: f64,
    pub rule: &'static str,
}

impl fmt::Display for InvalidParameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter {} = {} is refused: it must be {}", self.name, self.value, self.rule)
    }
}

impl std::error::Error for InvalidParameter {}

impl Skyhook {
    /// Every parameter finite; c_sky ≥ 0 (no negative damping), d and F_max > 0.
    pub fn validate(&self) -> Result<(), InvalidParameter> {
        let rules: [(&'static str, f64, bool, &'static str); 3] = [
            ("c_sky", self.c_sky, self.c_sky >= 0.0, "finite and >= 0"),
            ("d", self.d, self.d > 0.0, "finite and > 0"),
            ("F_max", self.f_max, self.f_max > 0.0, "finite and > 0"),
        ];
        match rules.into_iter().find(|&(_, value, ok, _)| !(ok && value.is_finite())) {
            Some((name, value, _, rule)) => Err(InvalidParameter { name, value, rule }),
            None => Ok(()),
        }
    }

    /// The body's vertical velocity at the left and right actuator.
    fn velocities(&self, body: BodyRates) -> [f64; 2] {
        [body.zv_dot + self.d * body.theta_v_dot, body.zv_dot - self.d * body.theta_v_dot]
    }

    /// The actuator forces for the body's rates. A product too large for f64 saturates like any
    /// other force beyond F_max.
    pub fn forces(&self, body: BodyRates) -> Forces {
        let [left, right] = self.velocities(body).map(|v| {
            // With c_sky = 0 and a velocity beyond f64 at a spring (huge rates times d), -c_sky·v
            // is 0·∞ = NaN: no damping gives no force.
            let raw = if self.c_sky == 0.0 { 0.0 } else { -self.c_sky * v };
            raw.clamp(-self.f_max, self.f_max)
        });
        Forces { left, right }
    }

    /// The change of the forces for a change `delta` of the rates, exact: −c_sky·δv where a force is
    /// within its limit, 0 where it is saturated, and at the limit the derivative in the direction
    /// of `delta` (0 outward, −c_sky·δv back inside).
    pub fn force_variation(&self, body: BodyRates, delta: BodyRates) -> Forces {
        let variation = |v: f64, dv: f64| {
            let (raw, change) = (-self.c_sky * v, -self.c_sky * dv);
            let outward = raw.abs() == self.f_max && raw * change > 0.0;
            if raw.abs() > self.f_max || outward {
                0.0
            } else {
                change
            }
        };
        let ([v_left, v_right], [dv_left, dv_right]) = (self.velocities(body), self.velocities(delta));
        Forces { left: variation(v_left, dv_left), right: variation(v_right, dv_right) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LAW: Skyhook = Skyhook { c_sky: 3000.0, d: 0.47, f_max: 5000.0 };

    #[test]
    fn the_force_opposes_the_velocity_at_each_spring() {
        let forces = LAW.forces(BodyRates { zv_dot: 0.5, theta_v_dot: 0.2 });
        assert_eq!(forces.left, -3000.0 * (0.5 + 0.47 * 0.2));
        assert_eq!(forces.right, -3000.0 * (0.5 - 0.47 * 0.2));
    }

    #[test]
    fn forces_are_limited_and_a_saturated_force_does_not_vary() {
        let body = BodyRates { zv_dot: -3.0, theta_v_dot: 0.0 };
        assert_eq!(LAW.forces(body), Forces { left: 5000.0, right: 5000.0 });
        let delta = BodyRates { zv_dot: 0.1, theta_v_dot: 0.0 };
        assert_eq!(LAW.force_variation(body, delta), Forces { left: 0.0, right: 0.0 });
        let huge = Skyhook { c_sky: 1e308, ..LAW }.forces(BodyRates { zv_dot: 1e10, theta_v_dot: 0.0 });
        assert_eq!(huge, Forces { left: -5000.0, right: -5000.0 });
        // Rates beyond f64 at the springs without damping: no force, not NaN.
        let undamped = Skyhook { c_sky: 0.0, d: 1e308, ..LAW }.forces(BodyRates { zv_dot: 0.0, theta_v_dot: 1e308 });
        assert_eq!(undamped, Forces { left: 0.0, right: 0.0 });
    }

    #[test]
    fn at_the_limit_the_variation_is_one_sided() {
        // v = 5000 / 3000 m/s gives exactly -F_max at both springs.
        let body = BodyRates { zv_dot: 5.0 / 3.0, theta_v_dot: 0.0 };
        assert_eq!(LAW.forces(body).left, -5000.0);
        let outward = BodyRates { zv_dot: 1e-3, theta_v_dot: 0.0 };
        let inward = BodyRates { zv_dot: -1e-3, theta_v_dot: 0.0 };
        assert_eq!(LAW.force_variation(body, outward).left, 0.0);
        assert_eq!(LAW.force_variation(body, inward).left, 3.0);
    }

    #[test]
    fn parameters_are_refused_by_name() {
        assert!(LAW.validate().is_ok());
        assert!(Skyhook { c_sky: 0.0, ..LAW }.validate().is_ok(), "a passive setting");
        for (law, name) in [
            (Skyhook { c_sky: -1.0, ..LAW }, "c_sky"),
            (Skyhook { d: 0.0, ..LAW }, "d"),
            (Skyhook { f_max: f64::INFINITY, ..LAW }, "F_max"),
            (Skyhook { c_sky: f64::NAN, ..LAW }, "c_sky"),
        ] {
            let error = law.validate().unwrap_err();
            assert_eq!(error.name, name);
            assert!(error.to_string().contains(name), "{error}");
        }
    }
}
