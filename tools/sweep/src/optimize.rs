//! Bounded optimisation of a [`Problem`] with argmin: a particle swarm over the box of bounds
//! (seeded, so the same command finds the same optimum), then Nelder-Mead from the swarm's best
//! design to polish it, on the box mapped onto all of ℝⁿ (x = low + (high − low)·(1 + sin u)/2),
//! so that the simplex can go anywhere and every design it tries is inside the bounds.
//!
//! Both methods only compare costs, which is what makes the feasibility ranking of
//! [`Problem::cost`] a sound way to handle the constraints.

use std::borrow::Borrow;
use std::sync::atomic::{AtomicUsize, Ordering};

use argmin::core::{CostFunction, Error, Executor, State};
use argmin::solver::neldermead::NelderMead;
use argmin::solver::particleswarm::ParticleSwarm;
use rand_xoshiro::rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::cli::{whole, FlagValue};
use crate::objective::{Constraint, Named, Objective, Problem};

/// Evaluates designs (each a value per bounded parameter) together, in parallel where it can, into
/// their characteristics `C` (a run's of the FMU, or a design's random-road statistics).
pub type Evaluate<'a, C> = dyn Fn(&[Vec<f64>]) -> Result<Vec<C>, String> + Sync + 'a;

/// What an optimiser's command line gives beside the design space: the objective, the
/// constraints and the settings.
#[derive(Default)]
pub struct Request {
    pub objective: Option<Objective>,
    pub constraints: Vec<Constraint>,
    pub settings: Settings,
}

impl Request {
    /// Takes `flag` (its value from `value`) if it is `--objective` or `--constraint` (of `C`'s
    /// names), `--seed`, `--particles` or `--iterations`; false for any other.
    pub fn take<C: Named>(&mut self, flag: &str, value: &mut FlagValue) -> Result<bool, String> {
        match flag {
            "--objective" => self.objective = Some(Objective::parse_for::<C>(&value("an expression")?)?),
            "--constraint" => self.constraints.push(Constraint::parse_for::<C>(&value("a constraint")?)?),
            "--seed" => self.settings.seed = whole(flag, &value("a number")?, 0)?,
            "--particles" => self.settings.particles = whole(flag, &value("a number")?, 2)? as usize,
            "--iterations" => self.settings.iterations = whole(flag, &value("a number")?, 1)?,
            _ => return Ok(false),
        }
        Ok(true)
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    pub particles: usize,
    /// Swarm iterations after the initial swarm.
    pub iterations: u64,
    /// Nelder-Mead iterations at most.
    pub polish_iterations: u64,
    pub seed: u64,
}

impl Default for Settings {
    fn default() -> Self {
        Self { particles: 24, iterations: 30, polish_iterations: 200, seed: 0 }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Outcome<C> {
    pub point: Vec<f64>,
    pub characteristics: C,
    /// The swarm's best design, before the polish.
    pub swarm_point: Vec<f64>,
    pub swarm_evaluations: usize,
    pub polish_evaluations: usize,
}

/// A box and the map from the unit cube onto it.
struct Bounds {
    low: Vec<f64>,
    high: Vec<f64>,
}

impl Bounds {
    fn map_unit(&self, s: &[f64]) -> Vec<f64> {
        let map = |((&low, &high), &s): ((&f64, &f64), &f64)| (low + (high - low) * s.clamp(0.0, 1.0)).min(high);
        self.low.iter().zip(&self.high).zip(s).map(map).collect()
    }
}

/// How the optimiser's parameters map onto the box.
#[derive(Clone, Copy)]
enum Coordinates {
    /// The unit cube, for the swarm.
    Unit,
    /// ℝⁿ through s = (1 + sin u)/2, for Nelder-Mead.
    Periodic,
}

struct Cost<'a, C> {
    problem: &'a Problem,
    evaluate: &'a Evaluate<'a, C>,
    bounds: &'a Bounds,
    coordinates: Coordinates,
    evaluations: AtomicUsize,
}

impl<C> Cost<'_, C> {
    fn design(&self, parameters: &[f64]) -> Vec<f64> {
        match self.coordinates {
            Coordinates::Unit => self.bounds.map_unit(parameters),
            Coordinates::Periodic => {
                let unit: Vec<f64> = parameters.iter().map(|u| (1.0 + u.sin()) / 2.0).collect();
                self.bounds.map_unit(&unit)
            }
        }
    }
}

impl<C: Named> CostFunction for Cost<'_, C> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, parameters: &Vec<f64>) -> Result<f64, Error> {
        Ok(self.bulk_cost(std::slice::from_ref(parameters))?[0])
    }

    /// The swarm's particles in one batch, so that they run in parallel.
    fn bulk_cost<P: Borrow<Vec<f64>>>(&self, parameters: &[P]) -> Result<Vec<f64>, Error> {
        let designs: Vec<Vec<f64>> = parameters.iter().map(|p| self.design(p.borrow())).collect();
        let characteristics = (self.evaluate)(&designs).map_err(Error::msg)?;
        self.evaluations.fetch_add(designs.len(), Ordering::Relaxed);
        Ok(characteristics.iter().map(|c| self.problem.cost(c)).collect())
    }
}

/// Minimises `problem` over the box `bounds` (low, high per parameter).
pub fn optimize<C: Named + Clone>(
    bounds: &[(f64, f64)],
    problem: &Problem,
    evaluate: &Evaluate<C>,
    settings: Settings,
) -> Result<Outcome<C>, String> {
    let dimensions = bounds.len();
    let fail = |e: Error| format!("the optimisation failed: {e}");
    let space = Bounds { low: bounds.iter().map(|b| b.0).collect(), high: bounds.iter().map(|b| b.1).collect() };
    let cost = |coordinates| Cost { problem, evaluate, bounds: &space, coordinates, evaluations: AtomicUsize::new(0) };

    let swarm = ParticleSwarm::new((vec![0.0; dimensions], vec![1.0; dimensions]), settings.particles.max(2))
        .with_rng_generator(Xoshiro256PlusPlus::seed_from_u64(settings.seed));
    let result = Executor::new(cost(Coordinates::Unit), swarm)
        .configure(|state| state.max_iters(settings.iterations))
        .timer(false)
        .run()
        .map_err(fail)?;
    let best = result.state.get_best_param().ok_or("the swarm found no design")?.position.clone();
    let swarm_cost = result.state.get_best_cost();
    let swarm_evaluations = result.problem.problem.as_ref().map_or(0, |c| c.evaluations.load(Ordering::Relaxed));
    let swarm_point = space.map_unit(&best);

    // The simplex: the swarm's best and a step of 0.1 rad (~5 % of the range at mid-box) along
    // each axis, in the direction that leads inwards.
    let start: Vec<f64> = best.iter().map(|s| (2.0 * s - 1.0).clamp(-1.0, 1.0).asin()).collect();
    let mut simplex = vec![start.clone()];
    for i in 0..dimensions {
        let mut vertex = start.clone();
        vertex[i] += if start[i] > 0.0 { -0.1 } else { 0.1 };
        simplex.push(vertex);
    }
    let tolerance = 1e-9 * swarm_cost.abs().min(1e90) + 1e-15;
    let polish = NelderMead::new(simplex).with_sd_tolerance(tolerance).map_err(fail)?;
    let result = Executor::new(cost(Coordinates::Periodic), polish)
        .configure(|state| state.max_iters(settings.polish_iterations))
        .timer(false)
        .run()
        .map_err(fail)?;
    let polished = result.state.get_best_param().ok_or("Nelder-Mead found no design")?.clone();
    let polished_cost = result.state.get_best_cost();
    let problem_after = result.problem.problem.as_ref();
    let polish_evaluations = problem_after.map_or(0, |c| c.evaluations.load(Ordering::Relaxed));
    let point = if polished_cost <= swarm_cost {
        problem_after.map_or_else(|| swarm_point.clone(), |c| c.design(&polished))
    } else {
        swarm_point.clone()
    };
    let characteristics = evaluate(std::slice::from_ref(&point))?.swap_remove(0);
    Ok(Outcome { point, characteristics, swarm_point, swarm_evaluations, polish_evaluations })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::objective::{Constraint, Objective};
    use crate::study::Characteristics;

    /// Characteristics that are known functions of two parameters (x, y): f1 = (x − 3)² + (y + 1)²,
    /// f3 = x, f4 = y, so that every optimum is known in closed form.
    fn quadratic(points: &[Vec<f64>]) -> Result<Vec<Characteristics>, String> {
        Ok(points
            .iter()
            .map(|p| {
                let (x, y) = (p[0], p[1]);
                Characteristics([(x - 3.0).powi(2) + (y + 1.0).powi(2), 0.0, 0.0, x, y, 0.0, 0.0, 0.0, 0.0])
            })
            .collect())
    }

    fn problem(objective: &str, constraints: &[&str]) -> Problem {
        Problem {
            objective: Objective::parse(objective).unwrap(),
            constraints: constraints.iter().map(|c| Constraint::parse(c).unwrap()).collect(),
        }
    }

    fn close(point: &[f64], expected: [f64; 2], tolerance: f64) -> bool {
        point.iter().zip(expected).all(|(a, b)| (a - b).abs() <= tolerance)
    }

    #[test]
    fn finds_an_interior_minimum() {
        let outcome =
            optimize(&[(0.0, 10.0), (-5.0, 5.0)], &problem("f1", &[]), &quadratic, Settings::default()).unwrap();
        assert!(close(&outcome.point, [3.0, -1.0], 1e-4), "{outcome:?}");
        assert!(outcome.characteristics.max_f1() < 1e-8);
        assert!(outcome.swarm_evaluations >= 24 * 30 && outcome.polish_evaluations > 0);
    }

    #[test]
    fn stops_at_the_bound_that_cuts_the_minimum_off() {
        // The minimum (3, −1) is outside; the nearest point of the box is (3, 0).
        let outcome =
            optimize(&[(0.0, 10.0), (0.0, 5.0)], &problem("f1", &[]), &quadratic, Settings::default()).unwrap();
        assert!(close(&outcome.point, [3.0, 0.0], 1e-4), "{outcome:?}");
        assert!(outcome.point[1] >= 0.0, "inside the bounds");
    }

    #[test]
    fn respects_an_active_constraint() {
        // f3 = x <= 2 cuts the minimum off: the optimum is (2, −1), where f1 = 1.
        let p = problem("f1", &["f3 <= 2"]);
        let outcome = optimize(&[(0.0, 10.0), (-5.0, 5.0)], &p, &quadratic, Settings::default()).unwrap();
        assert!(outcome.point[0] <= 2.0, "feasible: {outcome:?}");
        assert!(close(&outcome.point, [2.0, -1.0], 1e-3), "{outcome:?}");
        assert_eq!(p.violation(&outcome.characteristics), 0.0);
    }

    #[test]
    fn the_same_seed_finds_the_same_design() {
        let p = problem("f1 + f4", &["f4 >= -0.5"]);
        let run = |seed| {
            let settings = Settings { seed, ..Settings::default() };
            optimize(&[(0.0, 10.0), (-5.0, 5.0)], &p, &quadratic, settings).unwrap()
        };
        assert_eq!(run(7), run(7));
        // (x, y) = (3, −0.5): f1 + f4 = 0.25 − 0.5 on the constraint, the unconstrained optimum
        // (3, −1.5) being cut off by it.
        assert!(close(&run(7).point, [3.0, -0.5], 1e-3), "{:?}", run(7));
    }
}
