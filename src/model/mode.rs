//! The modes of the piecewise-linear model (docs/model.md, "Tyre contact and bump stops"): each
//! wheel in contact, in the air or separating, each suspension free or on a stop, and the rules by
//! which a mode gives way to another.

use std::fmt;

use super::params::Parameters;

/// A wheel's contact with the road.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Tyre {
    /// The tyre carries its linear load F_lin ≥ 0.
    Contact,
    /// Off the road and clear of it: the tyre's compression δ_t ≤ 0.
    Air,
    /// Off the road though still compressed (δ_t ≥ 0): the tyre's damping pulled its load to zero.
    /// Only with c_t > 0.
    Separating,
}

/// A suspension's bump stops.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stop {
    Free,
    /// Compressed beyond the jounce clearance.
    Jounce,
    /// Extended beyond the rebound clearance.
    Rebound,
}

/// Left (y = +b, +d) or right.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    Left,
    Right,
}

impl Side {
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    pub fn name(self) -> &'static str {
        match self {
            Self::Left => "left",
            Self::Right => "right",
        }
    }
}

/// One side's state: its wheel and its suspension.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SideMode {
    pub tyre: Tyre,
    pub stop: Stop,
}

/// The mode of the whole model, left then right.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Mode(pub [SideMode; 2]);

impl Mode {
    /// The study's: both wheels on the road, no stop touched.
    pub const STUDY: Mode = Mode([SideMode { tyre: Tyre::Contact, stop: Stop::Free }; 2]);

    pub fn side(&self, side: Side) -> SideMode {
        self.0[side as usize]
    }

    /// Whether the wheel on `side` is off the road (in the air or separating): its tyre acts not.
    pub fn off_road(&self, side: Side) -> bool {
        self.side(side).tyre != Tyre::Contact
    }

    /// What the equations of the mode depend on, as a number below [`Mode::DYNAMICS`]: per side,
    /// on the road or not and the stop. Air and separating share equations.
    pub fn dynamics(&self) -> u32 {
        let side = |s: SideMode| u32::from(s.tyre != Tyre::Contact) * 3 + s.stop as u32;
        side(self.0[0]) * 6 + side(self.0[1])
    }

    /// How many different [`Mode::dynamics`] there are.
    pub const DYNAMICS: u32 = 36;

    /// The mode as far as `parameters` allow it: without lift-off both wheels are on the road,
    /// without stops both suspensions free.
    pub fn allowed_by(&self, parameters: &Parameters) -> Mode {
        let mut allowed = *self;
        for side in &mut allowed.0 {
            if !parameters.tyre_lift_off {
                side.tyre = Tyre::Contact;
            }
            if !parameters.has_bump_stops() {
                side.stop = Stop::Free;
            }
        }
        allowed
    }

    /// The mode as one byte, for the serialized state: written down here, not the enums' order.
    pub fn code(&self) -> u8 {
        let side = |s: SideMode| TYRES.iter().position(|t| *t == s.tyre).unwrap_or(0) * 3 + s.stop as usize;
        (side(self.0[0]) * 9 + side(self.0[1])) as u8
    }

    /// The mode of a [`Mode::code`], if it is one.
    pub fn from_code(code: u8) -> Option<Mode> {
        let side = |c: u8| SideMode { tyre: TYRES[usize::from(c / 3)], stop: STOPS[usize::from(c % 3)] };
        (code < 81).then(|| Mode([side(code / 9), side(code % 9)]))
    }
}

const TYRES: [Tyre; 3] = [Tyre::Contact, Tyre::Air, Tyre::Separating];
const STOPS: [Stop; 3] = [Stop::Free, Stop::Jounce, Stop::Rebound];

impl fmt::Display for Tyre {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Contact => "contact",
            Self::Air => "air",
            Self::Separating => "separating",
        })
    }
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Free => "free",
            Self::Jounce => "jounce",
            Self::Rebound => "rebound",
        })
    }
}

/// A switching function's value and its rate at one instant. At exactly zero the rate decides
/// which side of zero the trajectory is on, so that a function resting at zero, or touching zero
/// and turning back, does not switch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Level {
    pub value: f64,
    pub rate: f64,
}

impl Level {
    pub fn below(self) -> bool {
        self.value < 0.0 || (self.value == 0.0 && self.rate < 0.0)
    }

    pub fn above(self) -> bool {
        self.value > 0.0 || (self.value == 0.0 && self.rate > 0.0)
    }
}

/// A side's switching functions at one instant (docs/model.md's table): the tyre's linear load
/// F_lin and compression δ_t, and the stop margins σ_j = δ + s_j, σ_r = s_r − δ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SideLevels {
    pub load: Level,
    pub compression: Level,
    pub jounce_margin: Level,
    pub rebound_margin: Level,
}

/// The wheel's state after the rules of docs/model.md at this instant. Without tyre damping
/// (`damped` false) the load is k_t·δ_t and a wheel is on the road or in the air: separating would
/// come only from the two functions' roundings disagreeing in the last digits at a switch.
pub fn settle_tyre(tyre: Tyre, levels: &SideLevels, damped: bool) -> Tyre {
    let (load, compression) = (levels.load, levels.compression);
    let mut tyre = tyre;
    // Each rule leads to a state whose own rule holds at the same levels: two passes at most.
    for _ in 0..3 {
        let next = match tyre {
            Tyre::Contact if load.below() => {
                if damped && compression.value > 0.0 {
                    Tyre::Separating
                } else {
                    Tyre::Air
                }
            }
            Tyre::Air if compression.above() => {
                if damped && load.below() {
                    Tyre::Separating
                } else {
                    Tyre::Contact
                }
            }
            Tyre::Separating if load.above() => Tyre::Contact,
            Tyre::Separating if compression.below() => Tyre::Air,
            unchanged => unchanged,
        };
        if next == tyre {
            break;
        }
        tyre = next;
    }
    tyre
}

/// The suspension's stop state after the rules at this instant (`stops`: whether there are any).
pub fn settle_stop(stop: Stop, levels: &SideLevels, stops: bool) -> Stop {
    if !stops {
        return Stop::Free;
    }
    let mut stop = stop;
    for _ in 0..3 {
        let next = match stop {
            Stop::Free if levels.jounce_margin.below() => Stop::Jounce,
            Stop::Free if levels.rebound_margin.below() => Stop::Rebound,
            Stop::Jounce | Stop::Rebound
                if (stop == Stop::Jounce && levels.jounce_margin.above())
                    || (stop == Stop::Rebound && levels.rebound_margin.above()) =>
            {
                Stop::Free
            }
            unchanged => unchanged,
        };
        if next == stop {
            break;
        }
        stop = next;
    }
    stop
}

#[cfg(test)]
mod tests {
    use super::*;

    fn levels(load: (f64, f64), compression: (f64, f64)) -> SideLevels {
        let level = |(value, rate)| Level { value, rate };
        let free = Level { value: 1.0, rate: 0.0 };
        SideLevels { load: level(load), compression: level(compression), jounce_margin: free, rebound_margin: free }
    }

    #[test]
    fn the_tyre_follows_the_table_of_the_documentation() {
        use Tyre::*;
        // Contact leaves when its load is negative: to air, or to separating while still compressed.
        assert_eq!(settle_tyre(Contact, &levels((5.0, -1.0), (1e-3, 0.0)), true), Contact);
        assert_eq!(settle_tyre(Contact, &levels((-1e-9, -1.0), (-5e-15, -1.0)), true), Air);
        assert_eq!(settle_tyre(Contact, &levels((-1.0, -1.0), (2e-3, -1.0)), true), Separating);
        // Air touches down when compressed, unless the load by the linear law is negative.
        assert_eq!(settle_tyre(Air, &levels((-1.0, 1.0), (-1e-3, 1.0)), true), Air);
        assert_eq!(settle_tyre(Air, &levels((2.0, 1.0), (1e-12, 1.0)), true), Contact);
        assert_eq!(settle_tyre(Air, &levels((-2.0, 1.0), (1e-3, 1.0)), true), Separating);
        // Separating ends with a positive load or a clear tyre.
        assert_eq!(settle_tyre(Separating, &levels((1.0, 1.0), (1e-3, 1.0)), true), Contact);
        assert_eq!(settle_tyre(Separating, &levels((-1.0, 1.0), (-1e-9, -1.0)), true), Air);
        assert_eq!(settle_tyre(Separating, &levels((-1.0, 1.0), (1e-3, -1.0)), true), Separating);
        // Without tyre damping the load's and the compression's roundings may disagree at a
        // switch (δ_t = +4e-15 m where F_lin = −1e-9 N): the wheel is in the air, never separating.
        assert_eq!(settle_tyre(Contact, &levels((-1e-9, -1.0), (4e-15, -5.8)), false), Air);
        assert_eq!(settle_tyre(Air, &levels((-1e-9, 1.0), (4e-15, 5.8)), false), Contact);
    }

    #[test]
    fn at_exactly_zero_the_rate_decides_and_rest_at_zero_keeps_the_state() {
        use Tyre::*;
        assert_eq!(settle_tyre(Contact, &levels((0.0, 0.0), (0.0, 0.0)), true), Contact, "resting at zero load");
        assert_eq!(settle_tyre(Air, &levels((0.0, 0.0), (0.0, 0.0)), true), Air, "resting at zero compression");
        assert_eq!(settle_tyre(Contact, &levels((0.0, -3.0), (0.0, -1.0)), true), Air, "leaving at zero load");
        assert_eq!(settle_tyre(Air, &levels((0.0, 3.0), (0.0, 1.0)), true), Contact, "touching down at a point");
    }

    #[test]
    fn stops_engage_beyond_their_clearances_and_only_if_there_are_any() {
        let mut at = levels((1.0, 0.0), (1.0, 0.0));
        at.jounce_margin = Level { value: -1e-6, rate: -1.0 };
        assert_eq!(settle_stop(Stop::Free, &at, true), Stop::Jounce);
        assert_eq!(settle_stop(Stop::Free, &at, false), Stop::Free);
        assert_eq!(settle_stop(Stop::Jounce, &at, true), Stop::Jounce);
        // Zero clearances: leaving jounce upwards is entering rebound.
        at.jounce_margin = Level { value: 1e-9, rate: 1.0 };
        at.rebound_margin = Level { value: -1e-9, rate: -1.0 };
        assert_eq!(settle_stop(Stop::Jounce, &at, true), Stop::Rebound);
    }

    #[test]
    fn every_mode_has_its_own_code_and_dynamics_ignore_only_how_a_wheel_is_off_the_road() {
        let mut seen = std::collections::HashSet::new();
        for code in 0..81u8 {
            let mode = Mode::from_code(code).unwrap();
            assert_eq!(mode.code(), code);
            assert!(mode.dynamics() < Mode::DYNAMICS);
            seen.insert(mode.dynamics());
        }
        assert_eq!(seen.len(), Mode::DYNAMICS as usize);
        assert_eq!(Mode::from_code(81), None);
        assert_eq!(Mode::STUDY.code(), 0);
        assert_eq!(Mode::STUDY.dynamics(), 0);
    }
}
