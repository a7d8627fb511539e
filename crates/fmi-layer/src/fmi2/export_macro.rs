//! [`crate::export_fmi2!`]: the FMI 2.0 C functions of one FMU library, as thin shims over the
//! bodies (`crate::fmi2::bodies`).

/// Whether `declared` (the generated LOG_CATEGORIES of an FMU) are the layer's categories, in
/// order: the first three, then `logEvents` exactly when the model logs events
/// ([`crate::Model::LOGS_EVENTS`]). [`crate::export_fmi2!`] checks it at compile time.
pub const fn declares_log_categories(declared: &[&str], logs_events: bool) -> bool {
    let ours = crate::logger::CATEGORY_NAMES;
    let expected = if logs_events { ours.len() } else { ours.len() - 1 };
    if declared.len() != expected {
        return false;
    }
    let mut i = 0;
    while i < expected {
        let (a, b) = (declared[i].as_bytes(), ours[i].as_bytes());
        if a.len() != b.len() {
            return false;
        }
        let mut j = 0;
        while j < a.len() {
            if a[j] != b[j] {
                return false;
            }
            j += 1;
        }
        i += 1;
    }
    true
}

/// Defines every `fmi2*` function of FMI 2.0, Co-Simulation and Model Exchange, for the
/// [`Model`](crate::Model) `$model`,
/// each a thin `extern "C"` shim over [`crate::exports`], with its signature checked against the
/// standard's header at compile time. Invoke it once per FMU library, in the module its tests
/// import the functions from, with the FMU's generated `LOG_CATEGORIES` (the LogCategories of its
/// modelDescription.xml, which must be the layer's) and its generated Model Exchange declaration
/// (whether a `<ModelExchange>` is there, how many continuous states and event indicators), which
/// must be what the `Model` serves; both are checked at compile time:
///
/// ```ignore
/// use crate::variables::{CONTINUOUS_STATES, LOG_CATEGORIES, MODEL_EXCHANGE};
/// fmi_layer::export_fmi2!(
///     HalfVehicleFmu,
///     log_categories = LOG_CATEGORIES,
///     model_exchange = (MODEL_EXCHANGE, CONTINUOUS_STATES.len(), NUMBER_OF_EVENT_INDICATORS)
/// );
/// ```
///
/// The 41 functions that take an instance come from the one list in `fmi2/calls.rs`
/// ([`crate::fmi2_instance_calls!`]); `fmi2Instantiate` and the two inquiries are written here.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty, log_categories = $categories:expr, model_exchange = $model_exchange:expr) => {
        $crate::check_declarations!($model, $categories, $model_exchange);
        #[allow(unused_imports)]
        use $crate::fmi2::types::*;
        $crate::fmi2_instance_calls!(export_shims fmi2 $model);
        $crate::export_shims!(plain [fmi2 $model]
            Instantiate(instanceName: fmi2String, fmuType: fmi2Type, fmuGUID: fmi2String, fmuResourceLocation: fmi2String, functions: *const fmi2CallbackFunctions, visible: fmi2Boolean, loggingOn: fmi2Boolean) -> fmi2Component => instantiate;
        );
        /// `fmi2GetTypesPlatform`: the standard's default types.
        #[unsafe(no_mangle)]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::fmi2::TYPES_PLATFORM.as_ptr()
        }
        const _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
        /// `fmi2GetVersion`: "2.0".
        #[unsafe(no_mangle)]
        pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::fmi2::VERSION.as_ptr()
        }
        const _: fmi2GetVersionTYPE = Some(fmi2GetVersion);
    };
}
