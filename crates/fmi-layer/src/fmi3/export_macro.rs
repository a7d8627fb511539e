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
        $crate::check_declarations!($model, $categories, $model_exchange);
        const _: () =
            assert!(!<$model as $crate::Model>::INSTANTIATION_TOKEN.is_empty(), "an FMI 3.0 model needs its instantiationToken");
        #[allow(unused_imports)]
        use $crate::fmi3::types::*;
        $crate::fmi3_instance_calls!(export_shims fmi3 $model);
        $crate::export_shims!(plain [fmi3 $model]
            InstantiateModelExchange(instanceName: fmi3String, instantiationToken: fmi3String, resourcePath: fmi3String, visible: fmi3Boolean, loggingOn: fmi3Boolean, instanceEnvironment: fmi3InstanceEnvironment, logMessage: fmi3LogMessageCallback) -> fmi3Instance => instantiate_model_exchange;
            InstantiateCoSimulation(instanceName: fmi3String, instantiationToken: fmi3String, resourcePath: fmi3String, visible: fmi3Boolean, loggingOn: fmi3Boolean, eventModeUsed: fmi3Boolean, earlyReturnAllowed: fmi3Boolean, requiredIntermediateVariables: *const fmi3ValueReference, nRequiredIntermediateVariables: usize, instanceEnvironment: fmi3InstanceEnvironment, logMessage: fmi3LogMessageCallback, intermediateUpdate: fmi3IntermediateUpdateCallback) -> fmi3Instance => instantiate_co_simulation;
            InstantiateScheduledExecution(instanceName: fmi3String, instantiationToken: fmi3String, resourcePath: fmi3String, visible: fmi3Boolean, loggingOn: fmi3Boolean, instanceEnvironment: fmi3InstanceEnvironment, logMessage: fmi3LogMessageCallback, clockUpdate: fmi3ClockUpdateCallback, lockPreemption: fmi3LockPreemptionCallback, unlockPreemption: fmi3UnlockPreemptionCallback) -> fmi3Instance => instantiate_scheduled_execution;
        );
        /// `fmi3GetVersion`: "3.0".
        #[unsafe(no_mangle)]
        pub extern "C" fn fmi3GetVersion() -> *const ::std::ffi::c_char {
            $crate::fmi3::VERSION.as_ptr()
        }
        const _: fmi3GetVersionTYPE = Some(fmi3GetVersion);
    };
}
