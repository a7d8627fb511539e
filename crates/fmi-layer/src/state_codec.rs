//! The serialized FMU state: an explicit, versioned byte format, never a memory image, so that a
//! state saved in one process (or on another machine) restores in another.
//!
//! ```text
//! magic (the model's 8 bytes) | format version u16 | GUID length u16, GUID bytes | payload length u32
//! | payload | FNV-1a 64 checksum of everything before it
//! payload: interface u8 (0 Co-Simulation, 1 Model Exchange), phase u8, stop-time-defined u8,
//!          then f64s: start time, stop time, time, the last step's start; then the model's own
//!          bytes (Model::encode)
//! ```
//! All numbers are little-endian. The model's part follows its variables, so it is tied to the
//! GUID, which is checked on reading. A decoded state must be one an instance can reach: a phase of
//! its interface, its times in order (start ≤ last step's start ≤ time, and for Co-Simulation
//! time ≤ stop; or nothing run yet).

use crate::instance::{stop_slack, Experiment, Simulation};
use crate::model::Model;
use crate::state_machine::{Interface, Phase};

/// Version 2 added the last step's start, version 3 the interface (and Model Exchange's phases),
/// version 4 the models' discrete states (HalfVehicleRoll's mode of its tyres and stops), version 5
/// HalfVehicleRoll's ISO 2631-1 comfort state (filters, integrals, running mean square, peak),
/// version 6 its `comfort` switch among the parameters.
const FORMAT_VERSION: u16 = 6;
/// The codes of the interfaces and phases in the bytes: written down here, so that a phase added to
/// the enum cannot change the meaning of a stored code.
const INTERFACES: [Interface; 2] = [Interface::CoSimulation, Interface::ModelExchange];
const PHASES: [Phase; 8] = [
    Phase::Instantiated,
    Phase::InitializationMode,
    Phase::StepComplete,
    Phase::EventMode,
    Phase::ContinuousTimeMode,
    Phase::Terminated,
    Phase::Error,
    // No state is taken within a step, where this phase lives; its code keeps the table whole.
    Phase::IntermediateUpdateMode,
];
/// Interface, phase, stop-time flag, start time, stop time, time, the last step's start.
const LAYER_LENGTH: usize = 3 + 8 * 4;
const CHECKSUM_LENGTH: usize = 8;

const fn header_length<M: Model>() -> usize {
    M::STATE_MAGIC.len() + 2 + 2 + M::GUID.len() + 4
}

const fn payload_length<M: Model>() -> usize {
    LAYER_LENGTH + M::STATE_LENGTH
}

/// The length of every serialized state of the FMU.
pub const fn serialized_length<M: Model>() -> usize {
    header_length::<M>() + payload_length::<M>() + CHECKSUM_LENGTH
}

pub fn encode<M: Model>(simulation: &Simulation<M>) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(serialized_length::<M>());
    bytes.extend_from_slice(&M::STATE_MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&(M::GUID.len() as u16).to_le_bytes());
    bytes.extend_from_slice(M::GUID.as_bytes());
    bytes.extend_from_slice(&(payload_length::<M>() as u32).to_le_bytes());
    let interface = INTERFACES.iter().position(|i| *i == simulation.interface).unwrap_or(0);
    let phase = PHASES.iter().position(|p| *p == simulation.phase).unwrap_or(0);
    bytes.extend_from_slice(&[interface as u8, phase as u8]);
    bytes.push(u8::from(simulation.experiment.stop_time.is_some()));
    let experiment = &simulation.experiment;
    let times = [experiment.start_time, experiment.stop_time.unwrap_or(0.0), simulation.time, simulation.step_start];
    for value in times {
        bytes.extend_from_slice(&value.to_le_bytes());
    }
    simulation.model.encode(&mut bytes);
    let checksum = fnv1a(&bytes);
    bytes.extend_from_slice(&checksum.to_le_bytes());
    debug_assert_eq!(bytes.len(), serialized_length::<M>());
    bytes
}

/// Reads a state written by [`encode`]; anything else is refused with the reason.
pub fn decode<M: Model>(bytes: &[u8]) -> Result<Simulation<M>, String> {
    let magic = &M::STATE_MAGIC;
    if bytes.len() < magic.len() || &bytes[..magic.len()] != magic {
        return Err(format!("not a serialized {} state (wrong magic bytes)", M::MODEL_IDENTIFIER));
    }
    let mut reader = Reader { bytes, at: magic.len() };
    let version = reader.u16()?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "format version {version}; this FMU reads version {FORMAT_VERSION} (serialized by another build of the FMU: serialize it again with this one)"
        ));
    }
    let guid_length = usize::from(reader.u16()?);
    let guid = reader.take(guid_length)?;
    if guid != M::GUID.as_bytes() {
        let found = String::from_utf8_lossy(guid);
        return Err(format!("written by an FMU with GUID {found:?}, not this one's {}", M::GUID));
    }
    let length = serialized_length::<M>();
    if reader.u32()? as usize != payload_length::<M>() || bytes.len() != length {
        return Err(format!("{} bytes where a state of this FMU has {length}", bytes.len()));
    }
    let (content, checksum) = bytes.split_at(length - CHECKSUM_LENGTH);
    if fnv1a(content).to_le_bytes() != checksum {
        return Err("checksum mismatch: the bytes were changed or truncated".into());
    }
    let interface = *INTERFACES.get(usize::from(reader.u8()?)).ok_or("unknown interface code")?;
    let phase = *PHASES.get(usize::from(reader.u8()?)).ok_or("unknown instance state code")?;
    if !phase.is_of(interface) || phase == Phase::IntermediateUpdateMode {
        return Err(format!(
            "state {} is not one of {} in which an FMU state is taken",
            phase.name(),
            interface.name()
        ));
    }
    let stop_defined = match reader.u8()? {
        0 => false,
        1 => true,
        other => return Err(format!("bad stop-time flag {other}")),
    };
    let mut times = [0.0; 4];
    for value in &mut times {
        *value = reader.finite("time")?;
    }
    let [start_time, stop, time, step_start] = times;
    let stop_time = stop_defined.then_some(stop);
    check_times(interface, phase, start_time, stop_time, time, step_start)?;
    let model = M::decode(reader.take(M::STATE_LENGTH)?)?;
    Ok(Simulation { interface, phase, experiment: Experiment { start_time, stop_time }, time, step_start, model })
}

/// The order an instance keeps its times in: the stop time not before the start time; then either
/// nothing run yet (time and the last step's start both 0, before initialisation: instantiated, or
/// an error there) or start ≤ the last step's start ≤ time, and time not past the stop time by more
/// than a master's rounding in Co-Simulation (a Model Exchange solver may evaluate past it).
fn check_times(
    interface: Interface,
    phase: Phase,
    start: f64,
    stop: Option<f64>,
    time: f64,
    step_start: f64,
) -> Result<(), String> {
    let not_started = time == 0.0 && step_start == 0.0 && matches!(phase, Phase::Instantiated | Phase::Error);
    if let Some(stop) = stop {
        if stop < start {
            return Err(format!("the stored stop time {stop} lies before the start time {start}"));
        }
        // Before initialisation the time is 0 whatever the experiment (fmi2SetupExperiment may
        // have set start and stop below it).
        let bounded = interface == Interface::CoSimulation && !not_started;
        if bounded && time > stop + stop_slack(time, stop, start) {
            return Err(format!("the stored time {time} lies after the stop time {stop}"));
        }
    }
    let in_order = start <= step_start && step_start <= time;
    if !(not_started || in_order) {
        return Err(format!(
            "the stored times are out of order: start {start}, last step from {step_start}, time {time}"
        ));
    }
    Ok(())
}

/// Reads a model's part of a state: the inverse of appending little-endian numbers.
pub struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, at: 0 }
    }

    /// A finite f64, or why not, naming `what`.
    pub fn finite(&mut self, what: &str) -> Result<f64, String> {
        let value = self.f64()?;
        if value.is_finite() {
            Ok(value)
        } else {
            Err(format!("the stored {what} is not finite"))
        }
    }

    pub fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|end| *end <= self.bytes.len());
        let end =
            end.ok_or_else(|| format!("truncated: {} bytes end before byte {}", self.bytes.len(), self.at + n))?;
        let taken = &self.bytes[self.at..end];
        self.at = end;
        Ok(taken)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let mut array = [0; N];
        array.copy_from_slice(self.take(N)?);
        Ok(array)
    }

    pub fn u8(&mut self) -> Result<u8, String> {
        Ok(self.array::<1>()?[0])
    }

    pub fn u16(&mut self) -> Result<u16, String> {
        self.array().map(u16::from_le_bytes)
    }

    pub fn u32(&mut self) -> Result<u32, String> {
        self.array().map(u32::from_le_bytes)
    }

    pub fn f64(&mut self) -> Result<f64, String> {
        self.array().map(f64::from_le_bytes)
    }
}

/// Rewrites the trailing checksum of `bytes` as [`encode`] would, whatever they hold: for tests and
/// fuzzers that damage a state on purpose and want the damage to reach the checks behind it.
pub fn reseal(bytes: &mut [u8]) {
    if let Some(end) = bytes.len().checked_sub(CHECKSUM_LENGTH) {
        let checksum = fnv1a(&bytes[..end]);
        bytes[end..].copy_from_slice(&checksum.to_le_bytes());
    }
}

/// FNV-1a, 64 bit: enough to catch corruption and truncation; this is no defence against forgery.
pub(crate) const fn fnv1a(bytes: &[u8]) -> u64 {
    let (mut hash, mut i) = (0xcbf2_9ce4_8422_2325_u64, 0);
    while i < bytes.len() {
        hash = (hash ^ bytes[i] as u64).wrapping_mul(0x0100_0000_01b3);
        i += 1;
    }
    hash
}

#[cfg(test)]
mod tests {
    use super::{INTERFACES, PHASES};
    use crate::state_machine::{Interface, Phase};

    /// The codes format versions 3 and 4 write: a state stored today must read back the same tomorrow.
    #[test]
    fn the_stored_codes_of_interfaces_and_phases_stay_put() {
        assert_eq!(INTERFACES, [Interface::CoSimulation, Interface::ModelExchange]);
        let codes = [
            (Phase::Instantiated, 0),
            (Phase::InitializationMode, 1),
            (Phase::StepComplete, 2),
            (Phase::EventMode, 3),
            (Phase::ContinuousTimeMode, 4),
            (Phase::Terminated, 5),
            (Phase::Error, 6),
            (Phase::IntermediateUpdateMode, 7),
        ];
        for (phase, code) in codes {
            assert_eq!(PHASES[code], phase);
        }
        assert_eq!(PHASES.len(), Phase::ALL.len(), "every phase has a code");
    }
}
