//! The life cycle's functions that both versions share: free, exit initialisation, terminate,
//! reset, debug logging.

use std::ffi::c_char;

use crate::boundary::{guard, handle, slice, with_instance, CStatus, Component, Flag, Handle};
use crate::error::CallError;
use crate::instance::Instance;
use crate::logger::{read_c_string, Category, Logger, Status};
use crate::model::Model;
use crate::state_machine::{CallTable, Interface, Phase, Version};

/// What an instantiate call asks for, read from its arguments.
pub struct Request<'a> {
    /// The exported function, for messages.
    pub function: &'static str,
    pub name: Option<&'a str>,
    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0) given.
    pub token: Option<&'a str>,
    /// The interface asked for, or why none can be.
    pub interface: Result<Interface, String>,
}

/// A new instance for a request that names this FMU and an interface it offers, or NULL with the
/// reason logged: what every instantiate function of both versions shares. `trace` gives the
/// arguments for `logCalls`.
pub(crate) fn instantiate_checked<M: Model, C: CallTable>(
    logger: Logger,
    request: Request,
    trace: impl FnOnce() -> String,
) -> Component {
    let refuse = |message: String| {
        logger.log(Status::Error, Category::StatusError, &format!("{}: {message}", request.function));
        std::ptr::null_mut()
    };
    let (expected, token_name, model_exchange) = match C::VERSION {
        Version::Fmi2 => (M::GUID, "GUID", "fmuType fmi2ModelExchange"),
        Version::Fmi3 => (M::INSTANTIATION_TOKEN, "instantiationToken", "Model Exchange"),
    };
    match request.name {
        None => return refuse("instanceName is NULL".into()),
        Some(name) if name.trim().is_empty() => {
            return refuse(format!("instanceName {name:?} is empty: the standard requires a non-empty name"))
        }
        Some(_) => {}
    }
    let interface = match request.interface {
        Ok(Interface::ModelExchange) if !M::MODEL_EXCHANGE => {
            return refuse(format!("{} offers Co-Simulation only; {model_exchange} refused", M::MODEL_IDENTIFIER))
        }
        Ok(interface) => interface,
        Err(message) => return refuse(message),
    };
    match request.token {
        Some(token) if token == expected => {}
        None => return refuse(format!("the {token_name} is NULL")),
        Some(other) => {
            return refuse(format!(
                "{token_name} \"{other}\" does not match this binary's {expected}: the modelDescription.xml and the library are from different builds"
            ))
        }
    }
    match Instance::<M>::new(logger, interface) {
        Ok(instance) => {
            // Instantiation is not a call on an instance, so it is not in the call lists.
            instance.trace(request.function, trace);
            Handle::into_component::<C>(instance)
        }
        Err(CallError(message)) => {
            eprintln!("{}: {}: {message}", M::MODEL_IDENTIFIER, request.function);
            std::ptr::null_mut()
        }
    }
}

pub unsafe fn free_instance<M: Model, C: CallTable>(call: C, c: Component) {
    guard((), || {
        if let Some(handle) = handle::<M, C>(c) {
            handle.instance.trace(call.name(), String::new);
            // Within a step's intermediate update the step resumes on this instance when the
            // callback returns: freeing it now would leave that step on freed memory.
            if handle.instance.phase() == Phase::IntermediateUpdateMode {
                let refused = CallError(
                    "not allowed in IntermediateUpdateMode: the step in progress resumes on this instance".into(),
                );
                handle.instance.finish(call, Err(refused));
                return;
            }
            handle.tag = 0;
            // SAFETY: `c` came from Box::into_raw in instantiate and is freed exactly once: the
            // tag was live and is now cleared.
            drop(unsafe { Box::from_raw(c.cast::<Handle<M>>()) });
        }
    })
}

pub unsafe fn exit_initialization_mode<M: Model, C: CallTable>(call: C, c: Component) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), String::new);
        instance.exit_initialization_mode()
    })
}

pub unsafe fn terminate<M: Model, C: CallTable>(call: C, c: Component) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), String::new);
        instance.terminate();
        Ok(())
    })
}

pub unsafe fn reset<M: Model, C: CallTable>(call: C, c: Component) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        instance.trace(call.name(), String::new);
        instance.reset()
    })
}

pub unsafe fn set_debug_logging<M: Model, C: CallTable>(
    call: C,
    c: Component,
    loggingOn: impl Flag,
    nCategories: usize,
    categories: *const *const c_char,
) -> CStatus {
    with_instance::<M, C>(c, call, |instance| {
        // SAFETY: the standard's contract for `categories`: nCategories valid string pointers.
        let pointers = unsafe { slice(categories, nCategories, "categories[]") }?;
        let mut names = Vec::with_capacity(pointers.len());
        for &p in pointers {
            // SAFETY: each entry is null or a NUL-terminated string, valid for the call.
            names.push(unsafe { read_c_string(p) }.ok_or_else(|| CallError("a category is NULL".into()))?);
        }
        let names: Vec<&str> = names.iter().map(|n| n.as_ref()).collect();
        instance.set_debug_logging(loggingOn.is_set(), &names);
        // After the setting, so that the call that turns logCalls on is traced too.
        instance.trace(call.name(), || format!("loggingOn={loggingOn}, categories={names:?}"));
        Ok(())
    })
}
