//! [`crate::export_fmi3!`]: the FMI 3.0 C functions of one FMU library, as thin shims over the
//! bodies (`crate::fmi3::bodies`).

/// Defines every `fmi3*` function of FMI 3.0 (Co-Simulation, Model Exchange, and the Scheduled
/// Execution entry point, which refuses) for the [`Model`](crate::Model) `$model`, each a thin
/// `extern "C"` shim with its signature checked against the standard's header at compile time.
/// Invoke it once per FMU library that offers FMI 3.0, beside [`crate::export_fmi2!`], with the
/// generated LogCategories and Model Exchange declaration of its FMI 3.0 modelDescription.xml,
/// checked at compile time as there; the model's `INSTANTIATION_TOKEN` must be that file's.
///
/// The functions that take an instance come from the one list in `fmi3/calls.rs`
/// ([`crate::fmi3_instance_calls!`]); the three instantiate functions and `fmi3GetVersion` are
/// written here.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty, log_categories = $categories:expr, model_exchange = $model_exchange:expr) => {
        const _: () = assert!(
            $crate::declares_log_categories($categories, <$model as $crate::Model>::LOGS_EVENTS),
            "LogCategories in the FMI 3.0 modelDescription.xml must be the FMI layer's"
        );
        const _: () = {
            let (declared, states, indicators) = $model_exchange;
            assert!(
                declared == <$model as $crate::Model>::MODEL_EXCHANGE
                    && states == <$model as $crate::Model>::CONTINUOUS_STATES
                    && indicators == <$model as $crate::Model>::EVENT_INDICATORS,
                "the Model must serve the Model Exchange that the FMI 3.0 modelDescription.xml declares"
            );
            assert!(!<$model as $crate::Model>::INSTANTIATION_TOKEN.is_empty(), "an FMI 3.0 model needs its instantiationToken");
        };
        #[allow(unused_imports)]
        use $crate::fmi3::types::*;
        $crate::fmi3_instance_calls!(export_fmi3_shims $model);

        /// `fmi3InstantiateModelExchange`.
        ///
        /// # Safety
        /// The FMI 3.0 standard's contract for this function.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3InstantiateModelExchange(
            instanceName: fmi3String,
            instantiationToken: fmi3String,
            resourcePath: fmi3String,
            visible: fmi3Boolean,
            loggingOn: fmi3Boolean,
            instanceEnvironment: fmi3InstanceEnvironment,
            logMessage: fmi3LogMessageCallback,
        ) -> fmi3Instance {
            // SAFETY: the caller keeps the standard's contract, which is the body's.
            unsafe {
                $crate::fmi3::bodies::instantiate_model_exchange::<$model>(
                    instanceName, instantiationToken, resourcePath, visible, loggingOn, instanceEnvironment, logMessage,
                )
            }
        }
        const _: fmi3InstantiateModelExchangeTYPE = Some(fmi3InstantiateModelExchange);

        /// `fmi3InstantiateCoSimulation`.
        ///
        /// # Safety
        /// The FMI 3.0 standard's contract for this function.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
            instanceName: fmi3String,
            instantiationToken: fmi3String,
            resourcePath: fmi3String,
            visible: fmi3Boolean,
            loggingOn: fmi3Boolean,
            eventModeUsed: fmi3Boolean,
            earlyReturnAllowed: fmi3Boolean,
            requiredIntermediateVariables: *const fmi3ValueReference,
            nRequiredIntermediateVariables: usize,
            instanceEnvironment: fmi3InstanceEnvironment,
            logMessage: fmi3LogMessageCallback,
            intermediateUpdate: fmi3IntermediateUpdateCallback,
        ) -> fmi3Instance {
            // SAFETY: the caller keeps the standard's contract, which is the body's.
            unsafe {
                $crate::fmi3::bodies::instantiate_co_simulation::<$model>(
                    instanceName,
                    instantiationToken,
                    resourcePath,
                    visible,
                    loggingOn,
                    eventModeUsed,
                    earlyReturnAllowed,
                    requiredIntermediateVariables,
                    nRequiredIntermediateVariables,
                    instanceEnvironment,
                    logMessage,
                    intermediateUpdate,
                )
            }
        }
        const _: fmi3InstantiateCoSimulationTYPE = Some(fmi3InstantiateCoSimulation);

        /// `fmi3InstantiateScheduledExecution`: logs why and returns NULL.
        ///
        /// # Safety
        /// The FMI 3.0 standard's contract for this function.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
            instanceName: fmi3String,
            instantiationToken: fmi3String,
            resourcePath: fmi3String,
            visible: fmi3Boolean,
            loggingOn: fmi3Boolean,
            instanceEnvironment: fmi3InstanceEnvironment,
            logMessage: fmi3LogMessageCallback,
            clockUpdate: fmi3ClockUpdateCallback,
            lockPreemption: fmi3LockPreemptionCallback,
            unlockPreemption: fmi3UnlockPreemptionCallback,
        ) -> fmi3Instance {
            // SAFETY: the caller keeps the standard's contract, which is the body's.
            unsafe {
                $crate::fmi3::bodies::instantiate_scheduled_execution::<$model>(
                    instanceName,
                    instantiationToken,
                    resourcePath,
                    visible,
                    loggingOn,
                    instanceEnvironment,
                    logMessage,
                    clockUpdate,
                    lockPreemption,
                    unlockPreemption,
                )
            }
        }
        const _: fmi3InstantiateScheduledExecutionTYPE = Some(fmi3InstantiateScheduledExecution);

        /// `fmi3GetVersion`: "3.0".
        #[unsafe(no_mangle)]
        pub extern "C" fn fmi3GetVersion() -> *const ::std::ffi::c_char {
            $crate::fmi3::VERSION.as_ptr()
        }
        const _: fmi3GetVersionTYPE = Some(fmi3GetVersion);
    };
}

/// The `extern "C"` shims of the listed calls for `$model`, each named `fmi3` + the call, checked
/// against the header's `fmi3…TYPE`, and handing its body the call.
#[doc(hidden)]
#[macro_export]
macro_rules! export_fmi3_shims {
    ([$model:ty] $($call:ident($($arg:ident: $type:ty),*) -> $ret:ty => $body:ident, $($allowed:expr),*;)*) => {
        $crate::paste::paste! {
            $(
                #[doc = concat!("`fmi3", stringify!($call), "`: see `", stringify!($body), "` in the FMI layer.")]
                ///
                /// # Safety
                /// The FMI 3.0 standard's contract for this function.
                #[unsafe(no_mangle)]
                #[allow(non_snake_case)]
                pub unsafe extern "C" fn [<fmi3 $call>]($($arg: $type),*) -> $ret {
                    // SAFETY: the caller keeps the standard's contract, which is the body's.
                    unsafe { $crate::fmi3::bodies::$body::<$model, _>($crate::fmi3::Call::$call, $($arg),*) }
                }
                const _: [<fmi3 $call TYPE>] = Some([<fmi3 $call>]);
            )*
        }
    };
}
