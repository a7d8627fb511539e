//! The physical parameters of the roll-plane model and the rules that make a parameter set valid.

use std::fmt;

/// The parameters of the 4-DOF roll-plane model, named after the study's symbols.
///
/// Defaults are the Land Rover Defender 110 values of docs/model.md, "Parameters"; `d` and `b` are not
/// published by the study (see their field docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Parameters {
    /// Sprung (body) mass m_v [kg].
    pub m_v: f64,
    /// Sprung-mass roll inertia I_vx [kg·m²].
    pub i_vx: f64,
    /// Unsprung mass (axle with both wheels) m_a [kg].
    pub m_a: f64,
    /// Unsprung-mass roll inertia I_ax [kg·m²].
    pub i_ax: f64,
    /// Suspension spring stiffness k, each side [N/m].
    pub k: f64,
    /// Suspension damping c, each side [N·s/m].
    pub c: f64,
    /// Tyre stiffness k_t, each side [N/m].
    pub k_t: f64,
    /// Tyre damping c_t, each side [N·s/m].
    pub c_t: f64,
    /// Half the lateral distance between the spring/damper units d [m]; chosen so that the roll on
    /// the sinusoidal road matches the study's.
    pub d: f64,
    /// Half track b [m]: half the Defender 110's 1.486 m track.
    pub b: f64,
    /// Gravitational acceleration g [m/s²], for the static tyre loads.
    pub g: f64,
    /// Bump-stop stiffness k_stop, each side [N/m]; 0: no bump stops.
    pub k_stop: f64,
    /// Suspension compression from the static position at which the jounce stop is met, s_j [m].
    pub clearance_jounce: f64,
    /// Suspension extension from the static position at which the rebound stop is met, s_r [m].
    pub clearance_rebound: f64,
    /// Whether a tyre lifts off the road instead of pulling the wheel down (the study's tyre does).
    pub tyre_lift_off: bool,
    /// Lateral offset of the seat whose ISO 2631-1 weighted acceleration is `aw_seat`, y_seat [m]
    /// (positive toward the left wheel, as y).
    pub y_seat: f64,
    /// Whether the ISO 2631-1 comfort filters and statistics are integrated (off, they stay at
    /// rest and a step costs the vehicle's alone).
    pub comfort: bool,
}

/// The largest |y_seat| [m]: a seat within the vehicle (the Defender is ~1.8 m wide); beyond
/// ten metres the value is a unit slip.
pub const MAX_SEAT_OFFSET: f64 = 10.0;

impl Default for Parameters {
    fn default() -> Self {
        Self {
            m_v: 2125.0,
            i_vx: 744.0,
            m_a: 232.0,
            i_ax: 45.08,
            k: 55_000.0,
            c: 5_700.0,
            k_t: 200_000.0,
            c_t: 0.0,
            d: 0.47,
            b: 0.743,
            g: 9.81,
            k_stop: 0.0,
            clearance_jounce: 0.1,
            clearance_rebound: 0.1,
            tyre_lift_off: false,
            y_seat: 0.4,
            comfort: true,
        }
    }
}

/// What a parameter must satisfy.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Requirement {
    /// Finite and > 0: masses, inertias, stiffnesses, lever arms.
    Positive,
    /// Finite and ≥ 0: dampings.
    NonNegative,
    /// Finite with |value| ≤ [`MAX_SEAT_OFFSET`]: the seat's offset.
    SeatOffset,
}

/// A parameter value that makes the model invalid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InvalidParameter {
    /// The study's symbol, as the FMU names the parameter.
    pub name: &'static str,
    pub value: f64,
    pub requirement: Requirement,
}

impl fmt::Display for InvalidParameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let rule = match self.requirement {
            Requirement::Positive => "finite and > 0",
            Requirement::NonNegative => "finite and >= 0",
            Requirement::SeatOffset => "finite, at most 10 m from the centre",
        };
        write!(f, "parameter {} = {} is invalid: it must be {rule}", self.name, self.value)
    }
}

impl std::error::Error for InvalidParameter {}

impl Parameters {
    /// Each real parameter with its name and rule, in the order of the study's table, then the
    /// contact parameters.
    pub fn rules(&self) -> [(&'static str, f64, Requirement); 15] {
        use Requirement::{NonNegative, Positive, SeatOffset};
        [
            ("m_v", self.m_v, Positive),
            ("I_vx", self.i_vx, Positive),
            ("m_a", self.m_a, Positive),
            ("I_ax", self.i_ax, Positive),
            ("k", self.k, Positive),
            ("c", self.c, NonNegative),
            ("k_t", self.k_t, Positive),
            ("c_t", self.c_t, NonNegative),
            ("d", self.d, Positive),
            ("b", self.b, Positive),
            ("g", self.g, NonNegative),
            ("k_stop", self.k_stop, NonNegative),
            ("clearance_jounce", self.clearance_jounce, NonNegative),
            ("clearance_rebound", self.clearance_rebound, NonNegative),
            ("y_seat", self.y_seat, SeatOffset),
        ]
    }

    /// The static load on each tyre of the symmetric vehicle, F_s = (m_v + m_a)·g/2 [N].
    pub fn static_tyre_load(&self) -> f64 {
        (self.m_v + self.m_a) * self.g / 2.0
    }

    /// Whether the suspension has bump stops (k_stop > 0).
    pub fn has_bump_stops(&self) -> bool {
        self.k_stop > 0.0
    }

    /// The first parameter that breaks its rule, if any.
    pub fn validate(&self) -> Result<(), InvalidParameter> {
        for (name, value, requirement) in self.rules() {
            let ok = value.is_finite()
                && match requirement {
                    Requirement::Positive => value > 0.0,
                    Requirement::NonNegative => value >= 0.0,
                    Requirement::SeatOffset => value.abs() <= MAX_SEAT_OFFSET,
                };
            if !ok {
                return Err(InvalidParameter { name, value, requirement });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_studys_and_valid() {
        let p = Parameters::default();
        assert_eq!((p.m_v, p.i_vx, p.m_a, p.i_ax), (2125.0, 744.0, 232.0, 45.08));
        assert_eq!((p.k, p.c, p.k_t, p.c_t, p.d, p.b), (55_000.0, 5_700.0, 200_000.0, 0.0, 0.47, 0.743));
        assert_eq!((p.g, p.k_stop, p.tyre_lift_off), (9.81, 0.0, false), "the study's linear tyre, no stops");
        // docs/model.md: 11.56 kN per tyre.
        assert!((p.static_tyre_load() - 11_561.085).abs() < 1e-9);
        assert_eq!(p.validate(), Ok(()));
    }

    #[test]
    fn each_invalid_value_is_named() {
        type Setter = fn(&mut Parameters, f64);
        let cases: [(Setter, &str, f64); 7] = [
            (|p, v| p.m_v = v, "m_v", 0.0),
            (|p, v| p.i_ax = v, "I_ax", -1.0),
            (|p, v| p.k_t = v, "k_t", f64::NAN),
            (|p, v| p.c = v, "c", -0.5),
            (|p, v| p.c_t = v, "c_t", f64::INFINITY),
            (|p, v| p.b = v, "b", 0.0),
            (|p, v| p.y_seat = v, "y_seat", 10.5),
        ];
        for (set, name, value) in cases {
            let mut p = Parameters::default();
            set(&mut p, value);
            let err = p.validate().unwrap_err();
            assert_eq!(err.name, name);
            assert!(err.to_string().contains(name), "{err}");
        }
        let zero_damping = Parameters { c: 0.0, ..Parameters::default() };
        assert_eq!(zero_damping.validate(), Ok(()));
        let right_seat = Parameters { y_seat: -10.0, ..Parameters::default() };
        assert_eq!(right_seat.validate(), Ok(()), "a seat may sit right of the centre");
    }
}
