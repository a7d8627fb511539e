//! One road through one FMU instance, every output recorded at every communication point.

use fmi::fmi2::schema::Causality;
use fmu_driver::drive::{self, InputMode, RoadTable, StartError, ROAD_INPUTS};
use fmu_driver::values::Readout;
use fmu_driver::{settings, Fmu, Variable};
use roads::Road;

use crate::plan::Plan;

/// A road's run: one row per communication point.
#[derive(Debug)]
pub struct Run<'fmu> {
    pub road: Road,
    /// `time`, then the road inputs, then every output of the FMU, by their FMU names (a Boolean
    /// output as 1 or 0).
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
    let input_references = drive::road_input_references(fmu)?;
    let outputs: Vec<&Variable> = fmu.of_causality(Causality::Output).collect();
    let parameters: Vec<&Variable> = fmu.of_causality(Causality::Parameter).collect();

    let fail = |e: String| format!("the {} road: {e}", road.name());
    let mut instance = fmu.instantiate(road.name().as_str()).map_err(fail)?;
    let table = RoadTable::sample(road, plan.step);
    drive::start(&mut instance, road.duration(), &plan.parameters).map_err(|e| match e {
        StartError::Parameters(e) => settings::refused_parameters(&plan.parameters, e),
        StartError::Call(e) => fail(e),
    })?;
    let mut parameter_values = vec![0.0; parameters.len()];
    Readout::new(&parameters).read(&mut instance, &mut parameter_values).map_err(fail)?;

    let mut rows = Vec::with_capacity(table.times.len());
    let mut output_values = vec![0.0; outputs.len()];
    drive::drive(
        &mut instance,
        &table,
        &input_references,
        plan.input_mode,
        &outputs,
        &mut output_values,
        |n, inputs, outputs| rows.push([&[table.times[n]][..], inputs, outputs].concat()),
    )
    .map_err(fail)?;

    let columns = std::iter::once("time").chain(ROAD_INPUTS.iter().map(|(name, _)| *name));
    Ok(Run {
        road: road.clone(),
        columns: columns.chain(outputs.iter().map(|v| v.name.as_str())).map(String::from).collect(),
        rows,
        parameters: parameters.into_iter().zip(parameter_values).collect(),
        step: plan.step,
        input_mode: plan.input_mode,
    })
}
