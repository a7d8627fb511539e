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
        const _: () = assert!(
            $crate::declares_log_categories($categories, <$model as $crate::Model>::LOGS_EVENTS),
            "LogCategories in modelDescription.xml must be the FMI layer's: logStatusError, logStatusWarning, logCalls, and logEvents if the model logs events"
        );
        const _: () = {
            let (declared, states, indicators) = $model_exchange;
            assert!(
                declared == <$model as $crate::Model>::MODEL_EXCHANGE
                    && states == <$model as $crate::Model>::CONTINUOUS_STATES
                    && indicators == <$model as $crate::Model>::EVENT_INDICATORS,
                "the Model must serve the Model Exchange that modelDescription.xml declares, with as many continuous states and event indicators"
            );
        };
        #[allow(unused_imports)]
        use $crate::fmi2::types::*;
        $crate::fmi2_instance_calls!(export_fmi2_shims $model);
        /// `fmi2Instantiate`: see `instantiate` in the FMI layer.
        ///
        /// # Safety
        /// The FMI 2.0 standard's contract for this function.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2Instantiate(
            instanceName: fmi2String,
            fmuType: fmi2Type,
            fmuGUID: fmi2String,
            fmuResourceLocation: fmi2String,
            functions: *const fmi2CallbackFunctions,
            visible: fmi2Boolean,
            loggingOn: fmi2Boolean,
        ) -> fmi2Component {
            // SAFETY: the caller keeps the standard's contract, which is the body's.
            unsafe {
                $crate::fmi2::bodies::instantiate::<$model>(instanceName, fmuType, fmuGUID, fmuResourceLocation, functions, visible, loggingOn)
            }
        }
        const _: fmi2InstantiateTYPE = Some(fmi2Instantiate);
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

/// The `extern "C"` shims of the listed calls for `$model`, each named `fmi2` + the call and checked
/// against the header's `fmi2…TYPE` (the list's last columns, the legal phases, are the state
/// table's). Each hands its body the call, so that the bodies both versions share know which one
/// they serve.
#[doc(hidden)]
#[macro_export]
macro_rules! export_fmi2_shims {
    ([$model:ty] $($call:ident($($arg:ident: $type:ty),*) -> $ret:ty => $body:ident, $($allowed:expr),*;)*) => {
        $crate::paste::paste! {
            $(
                #[doc = concat!("`fmi2", stringify!($call), "`: see `", stringify!($body), "` in the FMI layer.")]
                ///
                /// # Safety
                /// The FMI 2.0 standard's contract for this function.
                #[unsafe(no_mangle)]
                #[allow(non_snake_case)]
                pub unsafe extern "C" fn [<fmi2 $call>]($($arg: $type),*) -> $ret {
                    // SAFETY: the caller keeps the standard's contract, which is the body's.
                    unsafe { $crate::fmi2::bodies::$body::<$model, _>($crate::fmi2::Call::$call, $($arg),*) }
                }
                const _: [<fmi2 $call TYPE>] = Some([<fmi2 $call>]);
            )*
        }
    };
}
