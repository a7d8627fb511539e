//! FMI 3.0's own life-cycle functions: the three instantiate functions, entering initialisation
//! (which carries FMI 2.0's experiment), and the configuration mode no FMU here has.

use fmi_sys::fmi3::*;

use super::calls::Call;
use crate::boundary::{guard, handle, slice, with_instance, CStatus, Component};
use crate::error::CallError;
use crate::exports::{instantiate_checked, Request};
use crate::instance::IntermediateUpdate;
use crate::logger::{read_c_string, Callback, Category, Logger, Status};
use crate::model::Model;
use crate::state_machine::{CallTable, Interface};

/// What the instantiate functions share: their common arguments read, the request checked.
///
/// # Safety
/// The strings are null or NUL-terminated, valid for the call.
unsafe fn instantiate<M: Model>(
    function: &'static str,
    (instanceName, instantiationToken, loggingOn): (fmi3String, fmi3String, fmi3Boolean),
    (instanceEnvironment, logMessage): (fmi3InstanceEnvironment, fmi3LogMessageCallback),
    interface: Result<Interface, String>,
) -> Component {
    // SAFETY: per this function's contract.
    let (name, token) = unsafe { (read_c_string(instanceName), read_c_string(instantiationToken)) };
    let logger = Logger::new(Callback::Fmi3(logMessage), instanceEnvironment, name.as_deref().unwrap_or(""), loggingOn);
    let request = Request { function, name: name.as_deref(), token: token.as_deref(), interface };
    instantiate_checked::<M, Call>(logger, request, || {
        format!(
            "instanceName={:?}, instantiationToken={:?}, loggingOn={loggingOn}",
            name.as_deref().unwrap_or(""),
            M::INSTANTIATION_TOKEN
        )
    })
}

pub unsafe fn instantiate_model_exchange<M: Model>(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    guard(std::ptr::null_mut(), || {
        let arguments = (instanceName, instantiationToken, loggingOn);
        // SAFETY: the standard's contract: the strings are null or NUL-terminated.
        unsafe {
            instantiate::<M>(
                "fmi3InstantiateModelExchange",
                arguments,
                (instanceEnvironment, logMessage),
                Ok(Interface::ModelExchange),
            )
        }
    })
}

/// Co-Simulation without event mode (hasEventMode is false: an importer that asks for it is
/// refused) and without early return (never taken, so allowing it changes nothing). An importer
/// that gives the intermediate-update callback and registers inputs (requiredIntermediateVariables,
/// among the intermediateUpdate inputs) is called back at each step's end for the inputs there.
pub unsafe fn instantiate_co_simulation<M: Model>(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    _earlyReturnAllowed: fmi3Boolean,
    requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    guard(std::ptr::null_mut(), || {
        // SAFETY: the standard's contract: the array holds nRequiredIntermediateVariables elements.
        let required = unsafe {
            slice(requiredIntermediateVariables, nRequiredIntermediateVariables, "requiredIntermediateVariables[]")
        };
        let interface = match &required {
            _ if eventModeUsed => Err(format!(
                "eventModeUsed = true, but {} has no event mode in Co-Simulation (hasEventMode=\"false\")",
                M::MODEL_IDENTIFIER
            )),
            Err(CallError(message)) => Err(message.clone()),
            Ok(required) => match required.iter().find(|vr| !M::INTERMEDIATE_INPUTS.contains(vr)) {
                Some(vr) => Err(format!(
                    "requiredIntermediateVariables: value reference {vr} is not an intermediateUpdate variable; those are the inputs {:?}",
                    M::INTERMEDIATE_INPUTS
                )),
                None => Ok(Interface::CoSimulation),
            },
        };
        let arguments = (instanceName, instantiationToken, loggingOn);
        // SAFETY: the standard's contract: the strings are null or NUL-terminated.
        let component = unsafe {
            instantiate::<M>("fmi3InstantiateCoSimulation", arguments, (instanceEnvironment, logMessage), interface)
        };
        if let (Some(callback), Ok(inputs), Some(handle)) = (intermediateUpdate, required, handle::<M, Call>(component))
        {
            if !inputs.is_empty() {
                let update = IntermediateUpdate { callback, environment: instanceEnvironment, inputs: inputs.to_vec() };
                handle.instance.set_intermediate_update(Some(update));
            }
        }
        component
    })
}

/// No FMU here offers Scheduled Execution: exported because older importers require the symbol,
/// it logs why and returns NULL.
pub unsafe fn instantiate_scheduled_execution<M: Model>(
    instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    guard(std::ptr::null_mut(), || {
        // SAFETY: the standard's contract: instanceName is null or NUL-terminated.
        let name = unsafe { read_c_string(instanceName) };
        let logger = Logger::new(Callback::Fmi3(logMessage), instanceEnvironment, name.as_deref().unwrap_or(""), true);
        let message = format!(
            "fmi3InstantiateScheduledExecution: {} offers no Scheduled Execution (its modelDescription.xml has no <ScheduledExecution>); use Co-Simulation or Model Exchange",
            M::MODEL_IDENTIFIER
        );
        logger.log(Status::Error, Category::StatusError, &message);
        std::ptr::null_mut()
    })
}

/// FMI 3.0 gives the experiment here, where FMI 2.0 has fmi2SetupExperiment.
pub unsafe fn enter_initialization_mode<M: Model, C: CallTable>(
    call: C,
    c: Component,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), move || {
            format!("toleranceDefined={toleranceDefined}, tolerance={tolerance}, startTime={startTime}, stopTimeDefined={stopTimeDefined}, stopTime={stopTime}")
        });
        instance.setup_experiment(startTime, stopTimeDefined.then_some(stopTime))?;
        instance.enter_initialization_mode();
        Ok(())
    })
}

/// Legal in Instantiated, Step Mode and Event Mode, but only for an FMU with structural
/// parameters: none here has any.
pub unsafe fn enter_configuration_mode<M: Model, C: CallTable>(call: C, c: Component) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), String::new);
        crate::fail!("{} has no structural parameters: there is no configuration mode to enter", M::MODEL_IDENTIFIER)
    })
}

/// Legal only in the configuration modes, which are never entered: the state table refuses it.
pub unsafe fn exit_configuration_mode<M: Model, C: CallTable>(call: C, c: Component) -> CStatus {
    with_instance::<M, C>(c, call, |_| Ok(()))
}
