//! The instance's FMI 3.0-only part: Float64 arrays and C's bool through the model, Step Mode's
//! rule against a get after a set, Intermediate Update Mode within a step, adjoint derivatives.

use super::Instance;
use crate::error::CallResult;
use crate::fail;
use crate::model::Model;
use crate::state_machine::Phase;

/// The importer's intermediate-update callback (FMI 3.0 Co-Simulation) and the inputs it
/// registered, which it may set from there.
#[derive(Clone, Debug)]
pub struct IntermediateUpdate {
    pub callback: unsafe extern "C" fn(*mut std::ffi::c_void, f64, bool, bool, bool, bool, *mut bool, *mut f64),
    pub environment: *mut std::ffi::c_void,
    pub inputs: Vec<u32>,
}

impl<M: Model> Instance<M> {
    pub fn get_float64(&self, references: &[u32], values: &mut [f64]) -> CallResult {
        self.check_get_after_set()?;
        self.simulation.model.get_float64(self.simulation.time, references, values)
    }

    /// FMI 3.0's Step Mode: "calling fmi3Get{VariableType} is not allowed after
    /// fmi3Set{VariableType} without calling fmi3DoStep in between" (section 4.2.1).
    pub fn check_get_after_set(&self) -> CallResult {
        if self.set_since_step && self.simulation.phase == Phase::StepComplete {
            fail!("illegal call sequence: in StepMode a get may not follow a set without fmi3DoStep in between");
        }
        Ok(())
    }

    /// An FMI 3.0 set of `references`: in Step Mode, gets wait for the next step; in Intermediate
    /// Update Mode only the registered inputs (Float64s all) may be set.
    pub fn note_set(&mut self, references: &[u32]) -> CallResult {
        self.set_since_step |= self.simulation.phase == Phase::StepComplete;
        if self.simulation.phase == Phase::IntermediateUpdateMode {
            let registered = self.intermediate_update.as_ref().map_or(&[][..], |u| &u.inputs[..]);
            if let Some(vr) = references.iter().find(|vr| !registered.contains(vr)) {
                fail!(
                    "value reference {vr} is not among the inputs registered for intermediate update ({registered:?}): only those can be set in IntermediateUpdateMode"
                );
            }
        }
        Ok(())
    }

    pub fn set_float64(&mut self, references: &[u32], values: &[f64]) -> CallResult {
        self.note_set(references)?;
        self.simulation.model.set_float64(self.simulation.phase, references, values)
    }

    /// `fmi3GetBoolean`: the model's Booleans (0 or 1) as C's `bool`, a few at a time through a
    /// buffer on the stack.
    pub fn get_bools(&self, references: &[u32], values: &mut [bool]) -> CallResult {
        self.check_get_after_set()?;
        crate::model::check_scalars(references.len(), values.len())?;
        let mut buffer = [0i32; 32];
        for (references, values) in references.chunks(buffer.len()).zip(values.chunks_mut(buffer.len())) {
            let buffer = &mut buffer[..references.len()];
            self.simulation.model.get_boolean(references, buffer)?;
            values.iter_mut().zip(buffer.iter()).for_each(|(value, &b)| *value = b != 0);
        }
        Ok(())
    }

    /// `fmi3SetBoolean`, all or none, as the model's 0 and 1.
    pub fn set_bools(&mut self, references: &[u32], values: &[bool]) -> CallResult {
        self.note_set(references)?;
        crate::model::check_scalars(references.len(), values.len())?;
        let as_integers: Vec<i32> = values.iter().map(|&b| i32::from(b)).collect();
        self.set_boolean(references, &as_integers)
    }

    /// `fmi3GetAdjointDerivative`: vᵀ J for the seed v over the unknowns, from the directional
    /// derivatives along each known's unit vector (the columns of J), so exact wherever those are.
    pub fn get_adjoint_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        result: &mut [f64],
    ) -> CallResult {
        let mut column = vec![0.0; unknowns.len()];
        for (j, known) in knowns.iter().enumerate() {
            self.get_directional_derivative(unknowns, std::slice::from_ref(known), &[1.0], &mut column)?;
            result[j] = seed.iter().zip(&column).map(|(v, c)| v * c).sum();
        }
        Ok(())
    }

    /// FMI 3.0's intermediate update, if the importer asked for it.
    pub fn intermediate_update(&self) -> Option<&IntermediateUpdate> {
        self.intermediate_update.as_ref()
    }

    pub fn set_intermediate_update(&mut self, update: Option<IntermediateUpdate>) {
        self.intermediate_update = update;
    }

    /// Before the importer's intermediate update: the inputs now are the ramp's start, and only
    /// the registered inputs may be set until [`Self::end_intermediate_update`].
    pub fn begin_intermediate_update(&mut self) {
        self.simulation.model.hold_inputs_for_ramp();
        self.simulation.phase = Phase::IntermediateUpdateMode;
    }

    /// After it: back in Step Mode, with the inputs it set as the end of the next step's ramp —
    /// unless a call it made failed, which left the instance Terminated.
    /// After a ramped step: the slopes were the step's alone (FMI 3.0 has no call to set or
    /// clear them), so the inputs are held from the new communication point on, and output
    /// derivatives there are those of held inputs, as without intermediate update.
    pub fn end_ramp(&mut self) {
        self.simulation.model.end_ramp();
    }

    /// `fmi3SetFMUState`: a state serialized by the FMI 2.0 interface may carry what FMI 3.0 has
    /// not: FMI 2.0's error state (refused) and input slopes (cleared: FMI 3.0 cannot).
    pub fn adapt_restored_state_to_fmi3(&mut self) -> CallResult {
        if self.simulation.phase == Phase::Error {
            fail!("the FMU state was taken in FMI 2.0's error state, which FMI 3.0 does not have");
        }
        self.simulation.model.end_ramp();
        Ok(())
    }

    pub fn end_intermediate_update(&mut self, step_size: f64) -> CallResult {
        if self.simulation.phase != Phase::IntermediateUpdateMode {
            fail!("a call of the importer's intermediate update failed (see above): the step is not taken");
        }
        self.simulation.phase = Phase::StepComplete;
        self.simulation.model.ramp_to_set_inputs(step_size)
    }
}
