//! The report's tyre section: each wheel's smallest total load over a run and whether, when and for
//! how long it lost contact (docs/model.md, "Tyre lift-off" and "Tyre contact and bump stops").

use fmu_driver::output::significant;

use crate::simulate::Run;

/// One wheel over one run.
#[derive(Clone, Debug, PartialEq)]
pub struct Wheel {
    /// The smallest total tyre load F_z at the communication points, N.
    pub min_load: f64,
    /// The first communication point at which the contact output was false.
    pub first_lost: Option<f64>,
    /// How long it was false: each point at which it was counts the step that ends there.
    pub time_lost: f64,
}

/// The left and the right wheel of a run, from its `Fz_l`, `contact_l`, `Fz_r`, `contact_r`.
pub fn wheels(run: &Run) -> Result<[Wheel; 2], String> {
    let column = |name: &str| run.column(name).ok_or_else(|| format!("the FMU has no output {name} for the report"));
    let time = column("time")?;
    let wheel = |side: &str| -> Result<Wheel, String> {
        let (load, contact) = (column(&format!("Fz_{side}"))?, column(&format!("contact_{side}"))?);
        let lost: Vec<usize> = (0..contact.len()).filter(|&n| contact[n] == 0.0).collect();
        Ok(Wheel {
            min_load: load.into_iter().fold(f64::INFINITY, f64::min),
            first_lost: lost.first().map(|&n| time[n]),
            time_lost: lost.iter().filter(|&&n| n > 0).map(|&n| time[n] - time[n - 1]).sum(),
        })
    };
    Ok([wheel("l")?, wheel("r")?])
}

/// The section, for runs made with `tyre_lift_off` set to `lift_off`.
pub fn section(runs: &[Run], lift_off: bool) -> Result<String, String> {
    let meaning = if lift_off {
        "With `tyre_lift_off = true` a tyre carries no tension: contact lost means the wheel was off the \
         road, with no load (F_z = 0)."
    } else {
        "With `tyre_lift_off = false` (the study's linear tyre) contact lost means the load went negative: \
         the tyre pulled the wheel down, which a real tyre cannot, and the model is outside its validity \
         there (`tyre_lift_off = true` lets the wheel leave the road instead)."
    };
    let mut text = format!(
        "\n## Tyre loads and contact\n\nThe total tyre load F_z = F_s + F_t (static plus dynamic) of each \
         wheel, its smallest value over the run's communication points, and whether the wheel lost contact \
         (`contact_l`, `contact_r` false at a communication point): first when, and for how long in total, \
         to the communication step (each point without contact counts the step that ends there). {meaning}\n\n\
         | road | min Fz_l | min Fz_r | unit | left wheel lost contact | right wheel lost contact |\n\
         |---|---:|---:|---|---|---|\n"
    );
    for run in runs {
        let [left, right] = wheels(run)?;
        let (road, l, r) = (run.road.name(), significant(left.min_load / 1e3), significant(right.min_load / 1e3));
        text += &format!("| {road} | {l} | {r} | kN | {} | {} |\n", lost(&left), lost(&right));
    }
    Ok(text)
}

fn lost(wheel: &Wheel) -> String {
    match wheel.first_lost {
        None => "no".into(),
        Some(t) => format!("yes, from t = {} s, {} ms in total", significant(t), significant(wheel.time_lost * 1e3)),
    }
}

#[cfg(test)]
mod tests {
    use fmu_driver::drive::InputMode;
    use roads::{Road, RoadName};

    use super::*;

    #[test]
    fn the_smallest_load_and_the_time_without_contact() {
        let columns = ["time", "Fz_l", "contact_l", "Fz_r", "contact_r"].map(String::from).to_vec();
        let rows = [
            [0.0, 100.0, 1.0, 100.0, 1.0],
            [0.1, -5.0, 0.0, 50.0, 1.0],
            [0.2, -2.0, 0.0, 20.0, 1.0],
            [0.25, 3.0, 1.0, 30.0, 1.0],
            [0.3, -1.0, 0.0, 10.0, 1.0],
        ];
        let road = Road::study(RoadName::Obstacle);
        let rows = rows.iter().map(|r| r.to_vec()).collect();
        let run = Run { road, columns, rows, parameters: Vec::new(), step: 0.1, input_mode: InputMode::Hold };
        let [left, right] = wheels(&run).unwrap();
        assert_eq!((left.min_load, left.first_lost), (-5.0, Some(0.1)));
        assert!((left.time_lost - 0.25).abs() < 1e-15, "0.1 + 0.1 + 0.05: {}", left.time_lost);
        assert_eq!(right, Wheel { min_load: 10.0, first_lost: None, time_lost: 0.0 });
        assert_eq!(lost(&left), "yes, from t = 0.1000 s, 250.0 ms in total");
        let section = section(&[run], true).unwrap();
        assert!(section
            .contains("| obstacle | -0.005000 | 0.01000 | kN | yes, from t = 0.1000 s, 250.0 ms in total | no |"));
        assert!(section.contains("the wheel was off the road"), "{section}");
    }
}
