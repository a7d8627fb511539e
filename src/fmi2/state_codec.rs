//! The serialized FMU state: an explicit, versioned byte format, never a memory image, so that a
//! state saved in one process (or on another machine) restores in another.
//!
//! ```text
//! magic "HVRSTATE" | format version u16 | GUID length u16, GUID bytes | payload length u32 | payload
//! | FNV-1a 64 checksum of everything before it
//! payload: phase u8, stop-time-defined u8, then f64s: start time, stop time, time, inputs[6],
//!          input slopes[6], every parameter in modelDescription order (incl. initial state), state[8]
//! ```
//! All numbers are little-endian. The layout follows the variables, so it is tied to the GUID,
//! which is checked on reading.

use crate::model::{HalfVehicle, InputVector, Parameters, StateVector, INPUTS, STATES};
use crate::variables::{Parameter, GUID};

use super::instance::{slot, Experiment, Simulation};
use super::state_machine::Phase;

const MAGIC: &[u8; 8] = b"HVRSTATE";
const FORMAT_VERSION: u16 = 1;
const PHASES: [Phase; 5] =
    [Phase::Instantiated, Phase::InitializationMode, Phase::StepComplete, Phase::Terminated, Phase::Error];
const PAYLOAD_FLOATS: usize = 3 + 2 * INPUTS + Parameter::COUNT + STATES;
const PAYLOAD_LENGTH: usize = 2 + 8 * PAYLOAD_FLOATS;
const HEADER_LENGTH: usize = MAGIC.len() + 2 + 2 + GUID.len() + 4;
const CHECKSUM_LENGTH: usize = 8;

/// The length of every serialized state of this FMU.
pub const SERIALIZED_LENGTH: usize = HEADER_LENGTH + PAYLOAD_LENGTH + CHECKSUM_LENGTH;

pub fn encode(simulation: &Simulation) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(SERIALIZED_LENGTH);
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&(GUID.len() as u16).to_le_bytes());
    bytes.extend_from_slice(GUID.as_bytes());
    bytes.extend_from_slice(&(PAYLOAD_LENGTH as u32).to_le_bytes());
    let phase = PHASES.iter().position(|p| *p == simulation.phase).unwrap_or(0);
    bytes.push(phase as u8);
    bytes.push(u8::from(simulation.experiment.stop_time.is_some()));
    let mut parameters = *simulation.model.parameters();
    let mut initial_state = simulation.initial_state;
    let floats = [simulation.experiment.start_time, simulation.experiment.stop_time.unwrap_or(0.0), simulation.time]
        .into_iter()
        .chain(simulation.inputs.iter().copied())
        .chain(simulation.input_slopes.iter().copied())
        .chain(Parameter::ALL.map(|p| *slot(p, &mut parameters, &mut initial_state)))
        .chain(simulation.model.state().iter().copied());
    for value in floats {
        bytes.extend_from_slice(&value.to_le_bytes());
    }
    let checksum = fnv1a(&bytes);
    bytes.extend_from_slice(&checksum.to_le_bytes());
    debug_assert_eq!(bytes.len(), SERIALIZED_LENGTH);
    bytes
}

/// Reads a state written by [`encode`]; anything else is refused with the reason.
pub fn decode(bytes: &[u8]) -> Result<Simulation, String> {
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        return Err("not a serialized HalfVehicleRoll state (wrong magic bytes)".into());
    }
    let mut reader = Reader { bytes, at: MAGIC.len() };
    let version = reader.u16()?;
    if version != FORMAT_VERSION {
        return Err(format!("format version {version}; this FMU reads version {FORMAT_VERSION}"));
    }
    let guid_length = usize::from(reader.u16()?);
    let guid = reader.take(guid_length)?;
    if guid != GUID.as_bytes() {
        return Err(format!("written by an FMU with GUID {:?}, not this one's {GUID}", String::from_utf8_lossy(guid)));
    }
    if reader.u32()? as usize != PAYLOAD_LENGTH || bytes.len() != SERIALIZED_LENGTH {
        return Err(format!("{} bytes where a state of this FMU has {SERIALIZED_LENGTH}", bytes.len()));
    }
    let (content, checksum) = bytes.split_at(SERIALIZED_LENGTH - CHECKSUM_LENGTH);
    if fnv1a(content).to_le_bytes() != checksum {
        return Err("checksum mismatch: the bytes were changed or truncated".into());
    }
    let phase = *PHASES.get(usize::from(reader.u8()?)).ok_or("unknown instance state code")?;
    let stop_defined = match reader.u8()? {
        0 => false,
        1 => true,
        other => return Err(format!("bad stop-time flag {other}")),
    };
    let mut floats = [0.0; PAYLOAD_FLOATS];
    for value in &mut floats {
        *value = reader.f64()?;
        if !value.is_finite() {
            return Err("a stored value is not finite".into());
        }
    }
    let (times, rest) = floats.split_at(3);
    let (inputs, rest) = rest.split_at(INPUTS);
    let (slopes, rest) = rest.split_at(INPUTS);
    let (parameter_values, state) = rest.split_at(Parameter::COUNT);
    let mut parameters = Parameters::default();
    let mut initial_state = StateVector::zeros();
    for (parameter, value) in Parameter::ALL.into_iter().zip(parameter_values) {
        *slot(parameter, &mut parameters, &mut initial_state) = *value;
    }
    let mut model = HalfVehicle::new(parameters).map_err(|e| format!("stored {e}"))?;
    model.set_state(StateVector::from_column_slice(state));
    Ok(Simulation {
        phase,
        experiment: Experiment { start_time: times[0], stop_time: stop_defined.then_some(times[1]) },
        time: times[2],
        inputs: InputVector::from_column_slice(inputs),
        input_slopes: InputVector::from_column_slice(slopes),
        initial_state,
        model,
    })
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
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

    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.array::<1>()?[0])
    }

    fn u16(&mut self) -> Result<u16, String> {
        self.array().map(u16::from_le_bytes)
    }

    fn u32(&mut self) -> Result<u32, String> {
        self.array().map(u32::from_le_bytes)
    }

    fn f64(&mut self) -> Result<f64, String> {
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
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |hash, &b| (hash ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stepped() -> Simulation {
        let mut sim = Simulation::new().unwrap();
        sim.phase = Phase::StepComplete;
        sim.experiment.stop_time = Some(9.0);
        sim.inputs[0] = 0.02;
        sim.input_slopes[1] = -0.3;
        sim.model.set_parameters(Parameters { c: 4000.0, ..Parameters::default() }).unwrap();
        sim.model.step(0.37, &sim.inputs.clone(), Some(&sim.input_slopes.clone())).unwrap();
        sim.time = 0.37;
        sim
    }

    #[test]
    fn round_trip_keeps_every_value_bit_for_bit() {
        let sim = stepped();
        let bytes = encode(&sim);
        assert_eq!(bytes.len(), SERIALIZED_LENGTH);
        let back = decode(&bytes).unwrap();
        assert_eq!(encode(&back), bytes);
        assert_eq!(back.model.state(), sim.model.state());
        assert_eq!(back.model.parameters(), sim.model.parameters());
        assert_eq!((back.phase, back.experiment, back.time), (sim.phase, sim.experiment, sim.time));
    }

    #[test]
    fn damaged_bytes_are_refused_with_a_reason() {
        let bytes = encode(&stepped());
        for length in [0, 5, 8, 20, bytes.len() - 1] {
            assert!(decode(&bytes[..length]).is_err(), "truncated to {length}");
        }
        let mut flipped = bytes.clone();
        flipped[HEADER_LENGTH + 10] ^= 0x40;
        assert!(decode(&flipped).unwrap_err().contains("checksum"));
        let mut version = bytes.clone();
        version[8] = 2;
        assert!(decode(&version).unwrap_err().contains("version 2"));
        let mut foreign = bytes.clone();
        foreign[13] ^= 1;
        assert!(decode(&foreign).unwrap_err().contains("GUID"));
        assert!(decode(b"definitely not a state").unwrap_err().contains("magic"));
    }
}
