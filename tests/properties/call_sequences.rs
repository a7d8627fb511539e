//! Random call sequences with random arguments: every status as due, non-finite values refused.

use halfvehicleroll::fmi2::exports::*;
use proptest::prelude::*;
use proptest::sample::select;

use crate::common::{self, all_real_vrs};
use crate::fmi2_standard::Function;
use crate::*;

#[test]
fn random_call_sequences_get_the_statuses_that_are_due() {
    sequence_property("random_call_sequences_get_the_statuses_that_are_due", Range::Moderate, false);
}

/// A NaN (or infinity) among the values of a set is always fmi2Error, whatever the state, the other
/// values and references, and the call leaves every value as it was.
#[test]
fn a_non_finite_value_is_always_refused_and_changes_nothing() {
    let (_watchdog, mut runner) = watched_runner("a_non_finite_value_is_always_refused_and_changes_nothing");
    let setup = prop::collection::vec(op(Range::Moderate), 0..16);
    let bad = (prop::collection::vec((vr(), real()), 0..4), 0..5usize, select(all_real_vrs()), non_finite());
    runner
        .run(&(setup, bad), |(ops, (mut entries, at, vr, nan))| {
            let mut run = Run::new("nan", false);
            for op in &ops {
                run.apply(op)?;
            }
            let read = |run: &Run| common::all_real_bits(run.c).ok();
            let before = match &run.model {
                Some(m) if Function::GetReal.legal_in().contains(&m.state) => read(&run),
                _ => None,
            };
            entries.insert(at.min(entries.len()), (vr, nan));
            run.apply(&Op::SetReal { entries, null: Nulls(0) })?;
            let (vrs, values): (Vec<u32>, Vec<f64>) = (vec![vr], vec![nan]);
            prop_assert_eq!(unsafe { fmi2SetReal(run.c, vrs.as_ptr(), 1, values.as_ptr()) }, ERROR);
            if let Some(before) = before {
                prop_assert_eq!(read(&run), Some(before), "values changed by a refused fmi2SetReal");
            }
            run.finish()
        })
        .unwrap();
}
