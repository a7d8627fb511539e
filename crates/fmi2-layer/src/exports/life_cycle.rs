//! The life cycle: instantiate, free, experiment, initialisation, terminate, reset.

use fmi_sys::fmi2::*;

use super::{guard, handle, with_instance, Handle};
use crate::error::CallError;
use crate::instance::Instance;
use crate::logger::{read_c_string, Category, Logger, Status};
use crate::model::Model;
use crate::state_machine::{Call, Interface};

pub unsafe fn instantiate<M: Model>(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    _fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    guard(std::ptr::null_mut(), || {
        // SAFETY: `functions` is null or points to the master's callback struct for this call.
        let (callback, environment) = match unsafe { functions.as_ref() } {
            Some(f) => (f.logger, f.componentEnvironment),
            None => (None, std::ptr::null_mut()),
        };
        // SAFETY: the strings are null or NUL-terminated, valid for the call.
        let (name, guid) = unsafe { (read_c_string(instanceName), read_c_string(fmuGUID)) };
        let logger = Logger::new(callback, environment, name.as_deref().unwrap_or(""), loggingOn != 0);
        let refuse = |message: String| {
            logger.log(Status::Error, Category::StatusError, &format!("fmi2Instantiate: {message}"));
            std::ptr::null_mut()
        };
        match name.as_deref() {
            None => return refuse("instanceName is NULL".into()),
            Some(name) if name.trim().is_empty() => {
                return refuse(format!("instanceName {name:?} is empty: FMI 2.0 requires a non-empty name"))
            }
            Some(_) => {}
        }
        let interface = match fmuType {
            fmi2Type_fmi2CoSimulation => Interface::CoSimulation,
            fmi2Type_fmi2ModelExchange if M::MODEL_EXCHANGE => Interface::ModelExchange,
            fmi2Type_fmi2ModelExchange => {
                return refuse(format!(
                    "{} offers Co-Simulation only; fmuType fmi2ModelExchange refused",
                    M::MODEL_IDENTIFIER
                ))
            }
            other => {
                return refuse(format!("fmuType {other} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"))
            }
        };
        match guid.as_deref() {
            Some(g) if g == M::GUID => {}
            None => return refuse("fmuGUID is NULL".into()),
            Some(other) => {
                return refuse(format!(
                    "GUID \"{other}\" does not match this binary's {}: the modelDescription.xml and the library are from different builds",
                    M::GUID
                ))
            }
        }
        match Instance::<M>::new(logger, interface) {
            Ok(instance) => {
                // fmi2Instantiate is not a call on an instance, so it is not in the call list.
                instance.trace("fmi2Instantiate", || {
                    let (name, guid) = (name.as_deref().unwrap_or(""), M::GUID);
                    format!("instanceName={name:?}, fmuType={fmuType}, fmuGUID={guid:?}, visible={visible}, loggingOn={loggingOn}")
                });
                Box::into_raw(Box::new(Handle { tag: Handle::<M>::LIVE, instance })).cast()
            }
            Err(CallError(message)) => {
                eprintln!("{}: fmi2Instantiate: {message}", M::MODEL_IDENTIFIER);
                std::ptr::null_mut()
            }
        }
    })
}

pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    guard((), || {
        if let Some(handle) = handle::<M>(c) {
            handle.instance.trace(Call::FreeInstance.name(), String::new);
            handle.tag = 0;
            // SAFETY: `c` came from Box::into_raw in fmi2Instantiate and is freed exactly once: the
            // tag was live and is now cleared.
            drop(unsafe { Box::from_raw(c.cast::<Handle<M>>()) });
        }
    })
}

pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    with_instance::<M>(c, Call::SetupExperiment, |instance| {
        instance.trace(Call::SetupExperiment.name(), move || {
            format!("toleranceDefined={toleranceDefined}, tolerance={tolerance}, startTime={startTime}, stopTimeDefined={stopTimeDefined}, stopTime={stopTime}")
        });
        instance.setup_experiment(startTime, (stopTimeDefined != 0).then_some(stopTime))
    })
}

pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, Call::EnterInitializationMode, |instance| {
        instance.trace(Call::EnterInitializationMode.name(), String::new);
        instance.enter_initialization_mode();
        Ok(())
    })
}

pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, Call::ExitInitializationMode, |instance| {
        instance.trace(Call::ExitInitializationMode.name(), String::new);
        instance.exit_initialization_mode()
    })
}

pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, Call::Terminate, |instance| {
        instance.trace(Call::Terminate.name(), String::new);
        instance.terminate();
        Ok(())
    })
}

pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    with_instance::<M>(c, Call::Reset, |instance| {
        instance.trace(Call::Reset.name(), String::new);
        instance.reset()
    })
}
