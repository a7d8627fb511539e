//! What `spectral` refuses, with the message it gives: bad road, speed, coherence, band, seat,
//! unknown or initial-state parameters, invalid values and the non-linear model.

use spectral::{cli, statistics, Weightings};

fn refused(command_line: &str) -> String {
    let args = command_line.split_whitespace().map(String::from);
    match cli::parse(args) {
        Err(message) => message,
        Ok(Some(o)) => statistics(&o.parameters, &o.road, o.y_seat, &Weightings::iso2631())
            .map(|_| panic!("{command_line}: accepted"))
            .unwrap_err()
            .to_string(),
        Ok(None) => panic!("{command_line}: help"),
    }
}

#[test]
fn bad_input_is_refused_with_its_reason() {
    let cases = [
        ("--iso-class Q --V 20", "\"Q\" is not an ISO 8608 road class"),
        ("--iso-class AB --V 20", "is not an ISO 8608 road class"),
        ("--V 20", "give --iso-class CLASS"),
        ("--iso-class C", "give --V SPEED"),
        ("--iso-class C --V 0", "V = 0 is refused"),
        ("--iso-class C --V -3", "V = -3 is refused"),
        ("--iso-class C --V fast", "--V fast: expected a finite number"),
        ("--iso-class C --V 20 --rho 1.5", "rho = 1.5 is refused"),
        ("--iso-class C --V 20 --rho -0.1", "rho = -0.1 is refused"),
        ("--iso-class C --V 20 --band 3:1", "the band [3, 1] cycles/m is refused"),
        ("--iso-class C --V 20 --band 0.1", "expected LOW:HIGH"),
        ("--iso-class C --V 20 --y-seat inf", "--y-seat inf: expected a finite number"),
        ("--iso-class C --V 20 --set spring=1", "the FMU has no parameter spring; its parameters are m_v, I_vx"),
        ("--iso-class C --V 20 --set c", "expected NAME=VALUE"),
        ("--iso-class C --V 20 --set c=soft", "\"soft\" is not a finite number"),
        ("--iso-class C --V 20 --set zv_start=0.1", "zv_start is an initial state"),
        ("--iso-class C --V 20 --set comfort=false", "computed in closed form without it"),
        ("--iso-class C --V 20 --set m_v=0", "parameter m_v = 0 is invalid"),
        ("--iso-class C --V 20 --set k=1e30", "is off by orders of magnitude"),
        (
            "--iso-class C --V 20 --set tyre_lift_off=true",
            "tyre_lift_off = true: the random-road statistics are those of the linear model",
        ),
        ("--iso-class C --V 20 --set tyre_lift_off=maybe", "tyre_lift_off is a Boolean"),
        ("--iso-class C --V 20 --set k_stop=1e6", "k_stop > 0 (bump stops)"),
        ("--iso-class C --V 20 --set c=0", "c = c_t = 0: the undamped modes"),
        ("--iso-class C --V 20 --bogus", "unknown option --bogus"),
        ("--iso-class C --V", "--V needs a speed"),
    ];
    for (line, message) in cases {
        let error = refused(line);
        assert!(error.contains(message), "{line}: expected {message:?} in {error:?}");
    }
}

#[test]
fn good_input_in_either_form() {
    let options = cli::parse(
        "--iso-class=e --V=12.5 --rho 0.3 --band 0.02:2 --y-seat -0.3 --set c=4000 --set tyre_lift_off=false"
            .split_whitespace()
            .map(String::from),
    )
    .unwrap()
    .unwrap();
    assert_eq!(options.road.class, roads::iso8608::RoadClass::E);
    assert_eq!((options.road.speed, options.road.rho, options.y_seat), (12.5, 0.3, -0.3));
    assert_eq!(options.road.band, spectral::Band::Spatial(0.02, 2.0));
    assert_eq!((options.parameters.c, options.parameters.tyre_lift_off), (4000.0, false));
    assert!(statistics(&options.parameters, &options.road, options.y_seat, &Weightings::iso2631()).is_ok());
}
