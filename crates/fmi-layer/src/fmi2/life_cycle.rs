//! FMI 2.0's own life-cycle functions: instantiate, the experiment, entering initialisation.

use fmi_sys::fmi2::*;

use super::calls::Call;
use crate::boundary::{guard, with_instance};
use crate::exports::{instantiate_checked, Request};
use crate::logger::{read_c_string, Callback, Logger};
use crate::model::Model;
use crate::state_machine::{CallTable, Interface};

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
        let logger = Logger::new(Callback::Fmi2(callback), environment, name.as_deref().unwrap_or(""), loggingOn != 0);
        let interface = match fmuType {
            fmi2Type_fmi2CoSimulation => Ok(Interface::CoSimulation),
            fmi2Type_fmi2ModelExchange => Ok(Interface::ModelExchange),
            other => Err(format!("fmuType {other} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)")),
        };
        let request = Request { function: "fmi2Instantiate", name: name.as_deref(), token: guid.as_deref(), interface };
        instantiate_checked::<M, Call>(logger, request, || {
            let (name, guid) = (name.as_deref().unwrap_or(""), M::GUID);
            format!(
                "instanceName={name:?}, fmuType={fmuType}, fmuGUID={guid:?}, visible={visible}, loggingOn={loggingOn}"
            )
        })
    })
}

pub unsafe fn setup_experiment<M: Model, C: CallTable>(
    call: C,
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), move || {
            format!("toleranceDefined={toleranceDefined}, tolerance={tolerance}, startTime={startTime}, stopTimeDefined={stopTimeDefined}, stopTime={stopTime}")
        });
        instance.setup_experiment(startTime, (stopTimeDefined != 0).then_some(stopTime))
    })
}

pub unsafe fn enter_initialization_mode<M: Model, C: CallTable>(call: C, c: fmi2Component) -> fmi2Status {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), String::new);
        instance.enter_initialization_mode();
        Ok(())
    })
}
