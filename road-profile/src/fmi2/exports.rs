//! Every `fmi2*` function of FMI 2.0, exported for [`RoadProfileFmu`] by the shared
//! layer's macro, each signature checked against the standard's header at compile time.

use super::fmu::RoadProfileFmu;
use crate::variables::{CONTINUOUS_STATES, LOG_CATEGORIES, MODEL_EXCHANGE, NUMBER_OF_EVENT_INDICATORS};

fmi_layer::export_fmi2!(
    RoadProfileFmu,
    log_categories = LOG_CATEGORIES,
    model_exchange = (MODEL_EXCHANGE, CONTINUOUS_STATES.len(), NUMBER_OF_EVENT_INDICATORS)
);
