//! Every `fmi3*` function of FMI 3.0, exported for [`HalfVehicleFmu`] by the shared layer's macro,
//! each signature checked against the standard's header at compile time. The generated FMI 3.0
//! description has the FMI 2.0 one's log categories and Model Exchange (the generator checks
//! that), so the declaration is the same.

use crate::fmu::HalfVehicleFmu;
use crate::variables::{CONTINUOUS_STATES, LOG_CATEGORIES, MODEL_EXCHANGE, NUMBER_OF_EVENT_INDICATORS};

fmi_layer::export_fmi3!(
    HalfVehicleFmu,
    log_categories = LOG_CATEGORIES,
    model_exchange = (MODEL_EXCHANGE, CONTINUOUS_STATES.len(), NUMBER_OF_EVENT_INDICATORS)
);
