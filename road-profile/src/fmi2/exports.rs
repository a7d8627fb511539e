//! Every `fmi2*` function of FMI 2.0 Co-Simulation, exported for [`RoadProfileFmu`] by the shared
//! layer's macro, each signature checked against the standard's header at compile time.

use super::fmu::RoadProfileFmu;
use crate::variables::LOG_CATEGORIES;

fmi2_layer::export_fmi2!(RoadProfileFmu, log_categories = LOG_CATEGORIES);
