//! From the command line to what is run: every `--set` resolved to an FMU parameter or a road
//! setting and checked, before anything is simulated or written.

use fmu_driver::cli::check_communication_points;
use fmu_driver::drive::InputMode;
use fmu_driver::{settings, Fmu, Variable};
use roads::Road;

use crate::cli::Options;

#[derive(Debug)]
pub struct Plan<'fmu> {
    pub roads: Vec<Road>,
    /// The FMU parameters given with `--set`, with their values; the others keep their start values.
    pub parameters: Vec<(&'fmu Variable, f64)>,
    pub step: f64,
    pub input_mode: InputMode,
}

pub fn plan<'fmu>(options: &Options, fmu: &'fmu Fmu) -> Result<Plan<'fmu>, String> {
    let mut roads: Vec<Road> = options.roads.iter().map(|&name| Road::study(name)).collect();
    let parameters = settings::apply(&options.assignments, &mut roads, fmu)?;
    for road in &roads {
        check_communication_points(road, options.step)?;
    }
    let input_mode = InputMode::best_for(fmu, options.hold);
    Ok(Plan { roads, parameters, step: options.step, input_mode })
}
