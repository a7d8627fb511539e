//! Every `fmi2*` function of FMI 2.0 Co-Simulation, exported for [`SkyhookFmu`] by the shared
//! layer's macro, each signature checked against the standard's header at compile time.

use super::fmu::SkyhookFmu;
use crate::variables::LOG_CATEGORIES;

fmi2_layer::export_fmi2!(SkyhookFmu, log_categories = LOG_CATEGORIES);
