//! The packaged FMU, loaded as an FMI 2.0 importer loads it: the `fmi` crate unpacks the archive,
//! parses its modelDescription.xml and loads its binary, and every call goes through the C
//! functions that binary exports.
//!
//! The crate's `Instance<CS>` keeps its component handle private and has no wrapper for
//! `fmi2SetRealInputDerivatives`, so that function could not be called on one of its instances.
//! This module instantiates through the crate's raw binding (`FmiImport::binding`) instead, with the
//! crate's own callbacks, and wraps the few calls a co-simulation master needs, that one included.

use std::cell::RefCell;
use std::collections::HashMap;
use std::ffi::CString;
use std::marker::PhantomData;
use std::path::Path;
use std::sync::Once;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::schema::{Causality, ScalarVariableElement};
use fmi::fmi2::{binding, CallbackFunctions, Fmi2Status};
use fmi::traits::{FmiImport, FmiStatus};
use quick_xml::events::Event;
use quick_xml::{Reader, XmlVersion};

/// The types of variable the tools read and write; Integer, String and Enumeration variables are
/// not loaded (the vehicle has none).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    /// Carried as an f64 like every value, 1 for true and 0 for false, so that a run is one table
    /// of numbers.
    Boolean,
}

/// A Real or Boolean variable of the model description.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub causality: Causality,
    pub kind: Kind,
    /// Empty for a variable without a unit (every Boolean).
    pub unit: String,
    pub description: String,
    /// The start value, for a variable that has one.
    pub start: Option<f64>,
}

impl Variable {
    /// A value of this variable as a reader writes it: a Boolean as true or false.
    pub fn show(&self, value: f64) -> String {
        match self.kind {
            Kind::Real => value.to_string(),
            Kind::Boolean => (value != 0.0).to_string(),
        }
    }
}

pub struct Fmu {
    pub model_name: String,
    pub guid: String,
    /// Declared before `import` so that the library is unloaded before its unpacked folder goes.
    binding: binding::Fmi2Binding,
    import: Fmi2Import,
    /// Every Real and Boolean variable, in modelDescription.xml order.
    pub variables: Vec<Variable>,
    /// `canInterpolateInputs`: the FMU takes input derivatives and ramps its inputs over a step.
    pub can_interpolate_inputs: bool,
}

impl Fmu {
    pub fn load(path: &Path) -> Result<Self, String> {
        capture_fmu_messages();
        if !path.exists() {
            return Err(format!("there is no FMU at {}: package one with `cargo xtask fmu`", path.display()));
        }
        let fail = |e: &dyn std::fmt::Display| format!("cannot load the FMU {}: {e}", path.display());
        let import: Fmi2Import = fmi::import::from_path(path).map_err(|e| fail(&e))?;
        let description = import.model_description();
        let co_simulation = description.co_simulation.as_ref().ok_or_else(|| fail(&"it is not for Co-Simulation"))?;
        let binding = import.binding(&co_simulation.model_identifier).map_err(|e| fail(&e))?;
        let can_interpolate_inputs = co_simulation.can_interpolate_inputs.unwrap_or(false);
        let units = units_by_name(&import.archive_path().join("modelDescription.xml")).map_err(|e| fail(&e))?;
        let variables = description
            .get_model_variables()
            .filter_map(|v| {
                let (kind, start) = match &v.elem {
                    ScalarVariableElement::Real(real) => (Kind::Real, real.start),
                    ScalarVariableElement::Boolean(boolean) => (Kind::Boolean, boolean.start.map(f64::from)),
                    _ => return None,
                };
                Some(Variable {
                    name: v.name.clone(),
                    value_reference: v.value_reference,
                    causality: v.causality.clone(),
                    kind,
                    unit: units.get(&v.name).cloned().unwrap_or_default(),
                    description: v.description.clone().unwrap_or_default(),
                    start,
                })
            })
            .collect();
        let (model_name, guid) = (description.model_name.clone(), description.guid.clone());
        Ok(Self { model_name, guid, binding, import, variables, can_interpolate_inputs })
    }

    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    pub fn of_causality(&self, causality: Causality) -> impl Iterator<Item = &Variable> {
        self.variables.iter().filter(move |v| v.causality == causality)
    }

    pub fn instantiate(&self, instance_name: &str) -> Result<Instance<'_>, String> {
        let description = self.import.model_description();
        let text = |s: &str| CString::new(s).map_err(|_| format!("{s:?} contains a NUL character"));
        let (name, guid) = (text(instance_name)?, text(&description.guid)?);
        let resources = text(&self.import.canonical_resource_path_string())?;
        let callbacks = Box::<CallbackFunctions>::default();
        // SAFETY: the strings are NUL-terminated and live for the call; `CallbackFunctions` is the
        // crate's #[repr(C)] twin of fmi2CallbackFunctions, boxed so it outlives the instance.
        let component = unsafe {
            self.binding.fmi2Instantiate(
                name.as_ptr(),
                binding::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                resources.as_ptr(),
                (&*callbacks as *const CallbackFunctions).cast(),
                binding::fmi2False as binding::fmi2Boolean,
                binding::fmi2False as binding::fmi2Boolean,
            )
        };
        if component.is_null() {
            return Err(format!("fmi2Instantiate failed{}", fmu_messages()));
        }
        Ok(Instance { fmu: self, component, _callbacks: callbacks, orders: Vec::new(), _not_shared: PhantomData })
    }
}

/// One instantiated co-simulation slave, freed when dropped.
pub struct Instance<'fmu> {
    fmu: &'fmu Fmu,
    component: binding::fmi2Component,
    /// What fmi2Instantiate was given: an FMU may keep the pointer for its lifetime.
    _callbacks: Box<CallbackFunctions>,
    /// The orders given to fmi2SetRealInputDerivatives, kept so that a step allocates nothing.
    orders: Vec<binding::fmi2Integer>,
    /// An FMI component is not to be called from two threads.
    _not_shared: PhantomData<*mut ()>,
}

impl Instance<'_> {
    pub fn setup_experiment(&mut self, start_time: f64, stop_time: f64) -> Result<(), String> {
        let (no, yes) = (binding::fmi2False as binding::fmi2Boolean, binding::fmi2True as binding::fmi2Boolean);
        // SAFETY: a live component of this binding; plain values.
        let status = unsafe { self.binding().fmi2SetupExperiment(self.component, no, 0.0, start_time, yes, stop_time) };
        check("fmi2SetupExperiment", status)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), String> {
        // SAFETY: a live component of this binding.
        check("fmi2EnterInitializationMode", unsafe { self.binding().fmi2EnterInitializationMode(self.component) })
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), String> {
        // SAFETY: a live component of this binding.
        check("fmi2ExitInitializationMode", unsafe { self.binding().fmi2ExitInitializationMode(self.component) })
    }

    pub fn set_real(&mut self, references: &[u32], values: &[f64]) -> Result<(), String> {
        assert_eq!(references.len(), values.len());
        // SAFETY: both arrays hold `references.len()` elements and live for the call.
        let status = unsafe {
            self.binding().fmi2SetReal(self.component, references.as_ptr(), references.len(), values.as_ptr())
        };
        check("fmi2SetReal", status)
    }

    pub fn get_real(&mut self, references: &[u32], values: &mut [f64]) -> Result<(), String> {
        assert_eq!(references.len(), values.len());
        // SAFETY: both arrays hold `references.len()` elements; `values` is writable for the call.
        let status = unsafe {
            self.binding().fmi2GetReal(self.component, references.as_ptr(), references.len(), values.as_mut_ptr())
        };
        check("fmi2GetReal", status)
    }

    /// `values`: fmi2True or fmi2False each.
    pub fn set_boolean(&mut self, references: &[u32], values: &[binding::fmi2Boolean]) -> Result<(), String> {
        assert_eq!(references.len(), values.len());
        // SAFETY: both arrays hold `references.len()` elements and live for the call.
        let status = unsafe {
            self.binding().fmi2SetBoolean(self.component, references.as_ptr(), references.len(), values.as_ptr())
        };
        check("fmi2SetBoolean", status)
    }

    pub fn get_boolean(&mut self, references: &[u32], values: &mut [binding::fmi2Boolean]) -> Result<(), String> {
        assert_eq!(references.len(), values.len());
        // SAFETY: both arrays hold `references.len()` elements; `values` is writable for the call.
        let status = unsafe {
            self.binding().fmi2GetBoolean(self.component, references.as_ptr(), references.len(), values.as_mut_ptr())
        };
        check("fmi2GetBoolean", status)
    }

    /// `fmi2SetRealInputDerivatives` with the same order for every input: the inputs' `order`-th
    /// time derivatives at the start of the next step.
    pub fn set_real_input_derivatives(&mut self, references: &[u32], order: i32, values: &[f64]) -> Result<(), String> {
        assert_eq!(references.len(), values.len());
        if self.orders.len() != references.len() || self.orders.first() != Some(&order) {
            self.orders = vec![order as binding::fmi2Integer; references.len()];
        }
        // SAFETY: the three arrays hold `references.len()` elements and live for the call.
        let status = unsafe {
            self.fmu.binding.fmi2SetRealInputDerivatives(
                self.component,
                references.as_ptr(),
                references.len(),
                self.orders.as_ptr(),
                values.as_ptr(),
            )
        };
        check("fmi2SetRealInputDerivatives", status)
    }

    pub fn do_step(&mut self, current_communication_point: f64, step_size: f64) -> Result<(), String> {
        // No FMU state is ever restored, so every step is final.
        let final_step = binding::fmi2True as binding::fmi2Boolean;
        // SAFETY: a live component of this binding; plain values.
        let status =
            unsafe { self.binding().fmi2DoStep(self.component, current_communication_point, step_size, final_step) };
        // The call's name is formatted only on failure: this runs thousands of times per run.
        check_lazily(|| format!("fmi2DoStep at t = {current_communication_point}"), status)
    }

    /// `fmi2Reset`: back to the just-instantiated state with the start values, ready for another
    /// run (fmi2SetupExperiment, parameters, initialisation) without a new instance.
    pub fn reset(&mut self) -> Result<(), String> {
        // SAFETY: a live component of this binding.
        check("fmi2Reset", unsafe { self.binding().fmi2Reset(self.component) })
    }

    pub fn terminate(&mut self) -> Result<(), String> {
        // SAFETY: a live component of this binding.
        check("fmi2Terminate", unsafe { self.binding().fmi2Terminate(self.component) })
    }

    fn binding(&self) -> &binding::Fmi2Binding {
        &self.fmu.binding
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: the component came from fmi2Instantiate of this binding and is freed once, here.
        unsafe { self.binding().fmi2FreeInstance(self.component) }
    }
}

/// A call's status as a result; an error carries what the FMU logged about it.
fn check(call: &str, status: binding::fmi2Status) -> Result<(), String> {
    check_lazily(|| call.to_string(), status)
}

fn check_lazily(call: impl FnOnce() -> String, status: binding::fmi2Status) -> Result<(), String> {
    if status == binding::fmi2Status_fmi2OK {
        return Ok(());
    }
    match Fmi2Status::from(status).ok() {
        Ok(_) => Ok(()),
        Err(error) => Err(format!("{} failed ({error}){}", call(), fmu_messages())),
    }
}

/// The errors the FMU logged on this thread since the last call of this, as text to append to a
/// message.
fn fmu_messages() -> String {
    let messages = FMU_ERRORS.with(|errors| std::mem::take(&mut *errors.borrow_mut()));
    messages.iter().map(|m| format!("\n  the FMU says: {m}")).collect()
}

thread_local! {
    /// The FMU logs an error synchronously, from the call that fails and so on the thread that
    /// made it: kept per thread, each worker's messages stay with its own calls.
    static FMU_ERRORS: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

/// fmi-sys' C logger hands the FMU's messages to the `log` crate (module path "logger"): errors are
/// kept for the failing call's message, warnings shown as they come.
struct FmuLogger;

impl log::Log for FmuLogger {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Warn
    }

    fn log(&self, record: &log::Record) {
        if record.module_path() != Some("logger") || !self.enabled(record.metadata()) {
            return;
        }
        let message = format!("{}: {}", record.target(), record.args());
        if record.level() == log::Level::Error {
            FMU_ERRORS.with(|errors| errors.borrow_mut().push(message));
        } else {
            eprintln!("warning from the FMU: {message}");
        }
    }

    fn flush(&self) {}
}

fn capture_fmu_messages() {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        if log::set_boxed_logger(Box::new(FmuLogger)).is_ok() {
            log::set_max_level(log::LevelFilter::Warn);
        }
    });
}

/// The `unit` of each Real variable, by name.
fn units_by_name(model_description: &Path) -> Result<HashMap<String, String>, String> {
    let xml = std::fs::read_to_string(model_description).map_err(|e| format!("modelDescription.xml: {e}"))?;
    let mut reader = Reader::from_str(&xml);
    let mut units = HashMap::new();
    let mut variable = None;
    loop {
        let event = reader.read_event().map_err(|e| format!("modelDescription.xml: {e}"))?;
        let element = match &event {
            Event::Start(element) | Event::Empty(element) => element,
            Event::Eof => return Ok(units),
            _ => continue,
        };
        let attribute = |key: &str| -> Result<Option<String>, String> {
            let found = element.try_get_attribute(key).map_err(|e| format!("modelDescription.xml: {e}"))?;
            found
                .map(|a| a.normalized_value(XmlVersion::Implicit1_0).map(|v| v.into_owned()))
                .transpose()
                .map_err(|e| format!("modelDescription.xml: {e}"))
        };
        match element.name().as_ref() {
            "ScalarVariable" => variable = attribute("name")?,
            "Real" => {
                if let (Some(name), Some(unit)) = (variable.take(), attribute("unit")?) {
                    units.insert(name, unit);
                }
            }
            _ => {}
        }
    }
}
