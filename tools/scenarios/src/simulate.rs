//! One road through one FMU instance, as a co-simulation master drives it.

use fmi::fmi2::schema::Causality;
use roads::{Road, RoadSample};

use crate::fmu::{Fmu, Variable};
use crate::plan::{InputMode, Plan};

/// An input's value at an instant of the road.
type InputValue = fn(&RoadSample) -> f64;

/// The FMU inputs the road drives: the heights, and the rates (which drive the tyre damping).
const ROAD_INPUTS: [(&str, InputValue); 4] =
    [("z0l", |s| s.left.height), ("z0r", |s| s.right.height), ("dz0l", |s| s.left.rate), ("dz0r", |s| s.right.rate)];

fn road_inputs_at(road: &Road, t: f64) -> Vec<f64> {
    let sample = road.at(t);
    ROAD_INPUTS.iter().map(|(_, value)| value(&sample)).collect()
}

/// A road's run: one row per communication point.
#[derive(Debug)]
pub struct Run<'fmu> {
    pub road: Road,
    /// `time`, then the road inputs, then every output of the FMU, by their FMU names.
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
    /// Every parameter of the FMU with the value it reported after initialisation.
    pub parameters: Vec<(&'fmu Variable, f64)>,
    pub step: f64,
    pub input_mode: InputMode,
}

impl Run<'_> {
    /// The named column's values, or None if there is no such column.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let index = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|row| row[index]).collect())
    }
}

pub fn run<'fmu>(fmu: &'fmu Fmu, road: &Road, plan: &Plan) -> Result<Run<'fmu>, String> {
    let inputs: Vec<&Variable> = ROAD_INPUTS
        .iter()
        .map(|(name, _)| match fmu.variable(name) {
            Some(v) if v.causality == Causality::Input => Ok(v),
            _ => Err(format!("the FMU has no input {name}, which the road drives")),
        })
        .collect::<Result<_, _>>()?;
    let outputs: Vec<&Variable> = fmu.of_causality(Causality::Output).collect();
    let parameters: Vec<&Variable> = fmu.of_causality(Causality::Parameter).collect();
    let references = |variables: &[&Variable]| variables.iter().map(|v| v.value_reference).collect::<Vec<u32>>();
    let (input_references, output_references) = (references(&inputs), references(&outputs));

    let fail = |e: String| format!("the {} road: {e}", road.name());
    let mut instance = fmu.instantiate(road.name().as_str()).map_err(fail)?;
    let times = communication_points(road.duration(), plan.step);
    instance.setup_experiment(0.0, road.duration()).map_err(fail)?;
    // Before initialisation, when every parameter, fixed ones included, may still be set.
    let (given, values): (Vec<u32>, Vec<f64>) = plan.parameters.iter().map(|(v, x)| (v.value_reference, *x)).unzip();
    instance.set_real(&given, &values).map_err(|e| {
        let settings: Vec<String> = plan.parameters.iter().map(|(v, x)| format!("{} = {x}", v.name)).collect();
        format!("the FMU refuses the parameters given with --set ({}): {e}", settings.join(", "))
    })?;
    instance.enter_initialization_mode().map_err(fail)?;
    instance.exit_initialization_mode().map_err(fail)?;
    let mut parameter_values = vec![0.0; parameters.len()];
    instance.get_real(&references(&parameters), &mut parameter_values).map_err(fail)?;

    let mut rows = Vec::with_capacity(times.len());
    let mut output_values = vec![0.0; outputs.len()];
    for (i, &t) in times.iter().enumerate() {
        let input_values = road_inputs_at(road, t);
        instance.set_real(&input_references, &input_values).map_err(fail)?;
        instance.get_real(&output_references, &mut output_values).map_err(fail)?;
        rows.push([&[t][..], &input_values, &output_values].concat());
        let Some(&next) = times.get(i + 1) else { break };
        if plan.input_mode == InputMode::Interpolate {
            // The chord to the next point, not the tangent here: the ramp then interpolates the
            // road, which halves the error of following its tangent.
            let ahead = road_inputs_at(road, next);
            let slopes: Vec<f64> = ahead.iter().zip(&input_values).map(|(b, a)| (b - a) / (next - t)).collect();
            instance.set_real_input_derivatives(&input_references, 1, &slopes).map_err(fail)?;
        }
        instance.do_step(t, next - t).map_err(fail)?;
    }
    instance.terminate().map_err(fail)?;

    let columns = std::iter::once("time").chain(inputs.iter().chain(&outputs).map(|v| v.name.as_str()));
    Ok(Run {
        road: road.clone(),
        columns: columns.map(String::from).collect(),
        rows,
        parameters: parameters.into_iter().zip(parameter_values).collect(),
        step: plan.step,
        input_mode: plan.input_mode,
    })
}

/// t_n = n · step from 0 to `duration`, the last step shortened if `duration` is not a whole number
/// of steps (the FMU handles a variable step). Computed as products, not sums, so that no rounding
/// accumulates; a ratio within rounding of a whole number counts as one.
pub fn communication_points(duration: f64, step: f64) -> Vec<f64> {
    let ratio = duration / step;
    let whole = ratio.round();
    let steps = if (ratio - whole).abs() <= 1e-9 * whole.max(1.0) { whole } else { ratio.ceil() }.max(1.0) as usize;
    (0..=steps).map(|n| if n == steps { duration } else { n as f64 * step }).collect()
}

#[cfg(test)]
mod tests {
    use super::communication_points;

    #[test]
    fn communication_points_end_at_the_duration() {
        let points = communication_points(5.0, 1e-3);
        assert_eq!((points.len(), points[0], points[1], points[5000]), (5001, 0.0, 1e-3, 5.0));
        assert_eq!(points[1000], 1.0);
        assert_eq!(communication_points(1.0, 0.3), vec![0.0, 0.3, 0.6, 0.8999999999999999, 1.0]);
        assert_eq!(communication_points(1.0, 3.0), vec![0.0, 1.0]);
    }
}
