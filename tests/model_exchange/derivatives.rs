//! (a) The derivatives: A x + B u as the equations give them, and as Co-Simulation gives them.

use halfvehicleroll::fmi2::exports::*;

use crate::cases::{Case, Random};
use crate::common::physics::{self, INPUTS, OUTPUTS, STATES};
use crate::described::{from_me, to_me, vrs};
use crate::instance::Instance;
use crate::{assert_derivatives_are_the_equations, bits, close, OK};

#[test]
fn derivatives_are_a_x_plus_b_u_and_the_co_simulation_models() {
    let mut random = Random::new(18);
    let state_outputs = vrs(&STATES);
    for n in 0..200 {
        let case = Case::random(&mut random);
        let at = format!("case {n}: {case:?}");
        let me = Instance::me_at(&case, 0.0, "derivatives");
        // The `_start` parameters are Model Exchange's initial state too.
        assert_eq!(me.states().map(|x| from_me(&x).map(f64::to_bits)), Ok(case.x.map(f64::to_bits)), "{at}");
        let derivatives = from_me(&me.derivatives().unwrap());
        assert_derivatives_are_the_equations(&derivatives, &case.physics, &case.x, &case.u, &at);
        // Every output at the same point: y = C x + D u (the magnitudes f1–f4 as |·|).
        let outputs = me.get(&OUTPUTS).unwrap();
        for (name, fmu) in OUTPUTS.iter().zip(&outputs) {
            let (value, size) = physics::output_value(&case.physics.output(name), &case.x, &case.u);
            assert!(close(*fmu, value, size), "{at}: {name} = {fmu}, the equations give {value}");
        }

        // Co-Simulation's time derivatives of the state outputs at the same state and inputs: the
        // same numbers, bit for bit. Both interfaces compute them with the same code (the model's
        // `derivative`), so this is a sanity check that the two serve the same model with the same
        // parameters, state and inputs, not an independent test: the comparison with the equations
        // above is that.
        let cs = Instance::cs_at(&case, "derivatives-cs");
        let mut rates = vec![f64::NAN; state_outputs.len()];
        let orders = vec![1; state_outputs.len()];
        let status = unsafe {
            fmi2GetRealOutputDerivatives(cs.c, state_outputs.as_ptr(), 8, orders.as_ptr(), rates.as_mut_ptr())
        };
        assert_eq!(status, OK, "{at}");
        assert_eq!(bits(&rates), bits(&derivatives), "{at}");

        // And where a solver puts the state: fmi2SetContinuousStates, then new inputs.
        let moved = Case::random(&mut random);
        let moved = Case { physics: case.physics, ..moved };
        assert_eq!(me.set_states(&to_me(&moved.x)), OK);
        assert_eq!(me.set(&INPUTS, &moved.u), OK);
        assert_eq!(me.set_time(0.5 + n as f64), OK);
        let derivatives = from_me(&me.derivatives().unwrap());
        assert_derivatives_are_the_equations(&derivatives, &moved.physics, &moved.x, &moved.u, &format!("{at}, moved"));
        assert!(me.errors().is_empty() && cs.errors().is_empty(), "{at}: {:?} {:?}", me.errors(), cs.errors());
    }
}
