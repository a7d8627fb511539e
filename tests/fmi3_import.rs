//! The FMI 3.0 package loaded the way a Rust master loads it, with the `fmi` crate's FMI 3.0
//! import: its model description names the FMI 2.0 package's variables under the same value
//! references, and Co-Simulation and Model Exchange instances on the study's double bump give
//! what the FMI 2.0 package (loaded by the same crate, as tests/fmi_import.rs does) gives.

mod common;

use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet, ModelExchange};
use fmi::traits::FmiImport;
use fmi::EventFlags;
use roads::{Road, RoadName};

use common::packages::packaged_fmi3_fmu;
use common::physics::{DERIVATIVES, INPUTS, STATES};
use common::{import_packaged, output_vrs, real_outputs};
use halfvehicleroll::variables::CONTINUOUS_STATES;

const STEP: f64 = 1e-3;

fn import_fmi3() -> Fmi3Import {
    fmi::import::from_path(packaged_fmi3_fmu()).expect("the FMI 3.0 package loads")
}

/// A variable's value reference in the FMI 3.0 model description, by name.
fn vr(import: &Fmi3Import, name: &str) -> u32 {
    let variables = &import.model_description().model_variables;
    variables.find_by_name(name).unwrap_or_else(|| panic!("no variable {name}")).value_reference()
}

/// (z0l, z0r, dz0l, dz0r) of the double bump at t.
fn double_bump(road: &Road, t: f64) -> [f64; 4] {
    let sample = road.at(t);
    [sample.left.height, sample.right.height, sample.left.rate, sample.right.rate]
}

#[test]
fn the_model_description_is_fmi3_with_the_fmi2_variables() {
    let import = import_fmi3();
    let md = import.model_description();
    assert!(md.fmi_version.starts_with("3.0"), "{}", md.fmi_version);
    assert!(!md.instantiation_token.is_empty());
    let identifiers = (md.co_simulation.as_ref().map(|cs| cs.model_identifier.as_str()))
        .zip(md.model_exchange.as_ref().map(|me| me.model_identifier.as_str()));
    assert_eq!(identifiers, Some(("HalfVehicleRoll", "HalfVehicleRoll")));
    let fmi2 = import_packaged();
    for variable in fmi2.model_description().get_model_variables() {
        assert_eq!(vr(&import, &variable.name), variable.value_reference, "{}", variable.name);
    }
}

#[test]
fn co_simulation_on_the_double_bump_is_the_fmi2_packages() {
    let road = Road::study(RoadName::DoubleBump);
    let steps = (road.duration() / STEP).round() as usize;
    let import = import_fmi3();
    let mut fmi3 = import.instantiate_cs("fmi3-double-bump", false, false, false, false, &[]).expect("instantiates");
    fmi3.enter_initialization_mode(None, 0.0, None).unwrap();
    fmi3.exit_initialization_mode().unwrap();
    let fmi2_import = import_packaged();
    let mut fmi2 = fmi2_import.instantiate_cs("fmi2-double-bump", false, false).expect("instantiates");
    fmi2.setup_experiment(None, 0.0, None).unwrap();
    fmi2.enter_initialization_mode().unwrap();
    fmi2.exit_initialization_mode().unwrap();

    let road_vrs: Vec<u32> = INPUTS[..4].iter().map(|name| vr(&import, name)).collect();
    let outputs = output_vrs();
    let (mut got, mut expected) = (vec![0.0; outputs.len()], vec![0.0; outputs.len()]);
    let (mut differences, mut peaks) = (vec![0.0_f64; outputs.len()], vec![0.0_f64; outputs.len()]);
    let (mut event, mut terminate, mut early, mut reached) = (false, false, false, 0.0);
    for n in 0..steps {
        let t = n as f64 * STEP;
        let inputs = double_bump(&road, t);
        // The study's linear tyre warns of its negative load on this road: fmi3Warning is a success.
        fmi3.set_float64(&road_vrs, &inputs).unwrap();
        fmi3.do_step(t, STEP, true, &mut event, &mut terminate, &mut early, &mut reached).unwrap();
        assert!(
            !event && !terminate && !early && (reached - (t + STEP)).abs() <= 1e-12,
            "t = {t}: {event} {terminate} {early} {reached}"
        );
        fmi2.set_real(&road_vrs, &inputs).unwrap();
        fmi2.do_step(t, STEP, true).unwrap();
        fmi3.get_float64(&outputs, &mut got).unwrap();
        fmi2.get_real(&outputs, &mut expected).unwrap();
        for i in 0..outputs.len() {
            differences[i] = differences[i].max((got[i] - expected[i]).abs());
            peaks[i] = peaks[i].max(expected[i].abs());
        }
    }
    for (i, output) in real_outputs().iter().enumerate() {
        assert!(
            differences[i] <= 1e-12 * peaks[i],
            "{}: FMI 3.0 differs from FMI 2.0 by {:e} (peak {:e})",
            output.name(),
            differences[i],
            peaks[i]
        );
    }
    assert!(peaks[real_outputs().iter().position(|o| o.name() == "zv").unwrap()] > 0.01, "the bumps moved the body");
}

#[test]
fn model_exchange_gives_the_derivatives_co_simulation_arrives_with() {
    let road = Road::study(RoadName::DoubleBump);
    let import = import_fmi3();
    let mut cs = import.instantiate_cs("fmi3-cs", false, false, false, false, &[]).expect("instantiates");
    cs.enter_initialization_mode(None, 0.0, None).unwrap();
    cs.exit_initialization_mode().unwrap();
    let mut me = import.instantiate_me("fmi3-me", false, false).expect("instantiates for Model Exchange");
    me.enter_initialization_mode(None, 0.0, None).unwrap();
    me.exit_initialization_mode().unwrap();
    let mut flags = EventFlags::default();
    me.update_discrete_states(&mut flags).unwrap();
    assert!(!flags.discrete_states_need_update && !flags.terminate_simulation, "{flags:?}");
    let me_states: Vec<u32> = CONTINUOUS_STATES.iter().map(|v| vr(&import, v.name())).collect();
    assert_eq!(me.get_number_of_continuous_states().unwrap(), me_states.len());
    assert_eq!(CONTINUOUS_STATES[..8].iter().map(|v| v.name()).collect::<Vec<_>>(), STATES);
    me.enter_continuous_time_mode().unwrap();

    let input_vrs: Vec<u32> = INPUTS[..4].iter().map(|name| vr(&import, name)).collect();
    let derivative_vrs = DERIVATIVES.map(|name| vr(&import, name));
    let (mut event, mut terminate, mut early, mut reached) = (false, false, false, 0.0);
    // The comfort outputs that are functions of the states alone (below).
    let comfort = ["aw_z", "aw_seat", "aw_roll", "vdv_z"].map(|name| vr(&import, name));
    for n in 0..1500 {
        let t = n as f64 * STEP;
        let inputs = double_bump(&road, t);
        cs.set_float64(&input_vrs, &inputs).unwrap();
        cs.do_step(t, STEP, true, &mut event, &mut terminate, &mut early, &mut reached).unwrap();
        if n % 50 != 49 {
            continue;
        }
        // The step's input is still held at its end: ME at CS's state (the vehicle's and the
        // comfort states, which CS reads as locals) and that input.
        let (mut x, mut expected) = (vec![0.0; me_states.len()], [0.0; 8]);
        cs.get_float64(&me_states, &mut x).unwrap();
        cs.get_float64(&derivative_vrs, &mut expected).unwrap();
        me.set_time(t + STEP).unwrap();
        me.set_continuous_states(&x).unwrap();
        me.set_float64(&input_vrs, &inputs).unwrap();
        let mut dx = vec![f64::NAN; me_states.len()];
        me.get_continuous_state_derivatives(&mut dx).unwrap();
        for i in 0..8 {
            assert!(
                (dx[i] - expected[i]).abs() <= 1e-12 * expected[i].abs().max(1e-9),
                "t = {}: d{}/dt = {} in ME, CS's {} = {}",
                t + STEP,
                STATES[i],
                dx[i],
                DERIVATIVES[i],
                expected[i]
            );
        }
        // The comfort outputs that are functions of those states alone (the r.m.s. take T, MTVV
        // the peak of the points each was told of) are Co-Simulation's, bit for bit.
        let (mut me_comfort, mut cs_comfort) = ([f64::NAN; 4], [f64::NAN; 4]);
        me.get_float64(&comfort, &mut me_comfort).unwrap();
        cs.get_float64(&comfort, &mut cs_comfort).unwrap();
        assert_eq!(me_comfort, cs_comfort, "t = {}", t + STEP);
        let (mut enter_event_mode, mut stop) = (false, false);
        me.completed_integrator_step(true, &mut enter_event_mode, &mut stop).unwrap();
        assert!(!stop, "t = {}", t + STEP);
    }
    me.terminate().unwrap();
    cs.terminate().unwrap();
}
