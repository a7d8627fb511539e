//! ROAD.png: the figure a reader of the study knows, the road under each wheel and the body's heave
//! and roll over time, then across the foot the tyre loads, which show where a wheel leaves the
//! road; drawn into memory and encoded as PNG.

use figure::plotters::prelude::*;
use figure::plotters::style::text_anchor::{HPos, Pos, VPos};
use figure::plotters::style::{FontStyle, RGBColor};
use figure::{drawing, house_style, padded_range, render_png, tick_label, FONT};
use fmu_driver::drive::InputMode;
use fmu_driver::Fmu;

use crate::report;
use crate::simulate::Run;

const WIDTH: u32 = 1800;
const HEIGHT: u32 = 1960;
/// The title's height; below it three rows of two panels, then the full-width one.
const HEADER: u32 = 100;

const LEFT: RGBColor = RGBColor(31, 119, 180);
const RIGHT: RGBColor = RGBColor(214, 39, 40);
const BODY: RGBColor = RGBColor(20, 20, 20);

struct Curve {
    /// The FMU variable, as in the CSV's header.
    variable: &'static str,
    legend: &'static str,
    colour: RGBColor,
}

struct Panel {
    title: &'static str,
    /// The y axis' quantity; the FMU's unit of the first curve follows it.
    quantity: &'static str,
    curves: &'static [Curve],
    /// Shows only the time around the bumps, which take a few hundredths of the run.
    zoom_to_bumps: bool,
    /// Draws y = 0 (and keeps it in view): a tyre load below it is a wheel pulled down.
    zero_line: bool,
}

/// A panel of one body output over the whole run, in black, with the variable's name as its legend.
macro_rules! body_panel {
    ($title:literal, $quantity:literal, $variable:literal) => {
        Panel {
            title: $title,
            quantity: $quantity,
            curves: &[Curve { variable: $variable, legend: $variable, colour: BODY }],
            zoom_to_bumps: false,
            zero_line: false,
        }
    };
}

/// A panel of a left and a right wheel's variable, around the bumps, in the wheels' colours.
macro_rules! wheels_panel {
    ($title:literal, $quantity:literal, $left:literal, $right:literal, zero_line: $zero_line:literal) => {
        Panel {
            title: $title,
            quantity: $quantity,
            curves: &[
                Curve { variable: $left, legend: concat!($left, ", left wheel"), colour: LEFT },
                Curve { variable: $right, legend: concat!($right, ", right wheel"), colour: RIGHT },
            ],
            zoom_to_bumps: true,
            zero_line: $zero_line,
        }
    };
}

/// Row by row, two panels a row, and the last one across the whole width.
const PANELS: [Panel; 7] = [
    wheels_panel!("Road under each wheel", "road height z_0", "z0l", "z0r", zero_line: false),
    body_panel!("Body heave displacement", "z_v", "zv"),
    body_panel!("Body heave velocity", "dz_v/dt", "zv_dot"),
    body_panel!("Body heave acceleration", "d²z_v/dt²", "zv_ddot"),
    body_panel!("Body roll angle", "θ_v", "theta_v"),
    body_panel!("Body roll rate", "dθ_v/dt", "theta_v_dot"),
    wheels_panel!("Total tyre load on each wheel", "tyre load F_z", "Fz_l", "Fz_r", zero_line: true),
];

pub fn render(run: &Run, fmu: &Fmu) -> Result<Vec<u8>, String> {
    let time = run.column("time").ok_or("the run has no time column")?;
    let mut panels = Vec::new();
    for panel in &PANELS {
        let mut curves = Vec::new();
        for curve in panel.curves {
            let values = run.column(curve.variable).ok_or_else(|| format!("no column {} to plot", curve.variable))?;
            curves.push((curve, values));
        }
        let unit = fmu.variable(panel.curves[0].variable).map_or("", |v| v.unit.as_str());
        panels.push((panel, format!("{} [{unit}]", panel.quantity), curves));
    }

    render_png(WIDTH, HEIGHT, |root| {
        let (header, body) = root.split_vertically(HEADER);
        let centre = |size: f64, style: FontStyle| {
            TextStyle::from((FONT, size, style).into_font()).pos(Pos::new(HPos::Center, VPos::Top))
        };
        let title = format!("{} FMU: {}", fmu.model_name, run.road.name().description());
        header.draw_text(&title, &centre(32.0, FontStyle::Bold), (WIDTH as i32 / 2, 14)).map_err(drawing)?;
        header.draw_text(&subtitle(run), &centre(22.0, FontStyle::Normal), (WIDTH as i32 / 2, 60)).map_err(drawing)?;
        let whole_run = (0.0, run.road.duration());
        let (grid, foot) = body.split_vertically((HEIGHT - HEADER) * 3 / 4);
        let mut areas = grid.split_evenly((3, 2));
        areas.push(foot);
        for (area, (panel, axis, curves)) in areas.iter().zip(&panels) {
            let (title, window) = match (panel.zoom_to_bumps, bumps_window(run)) {
                (true, Some(detail)) => (format!("{} (detail)", panel.title), detail),
                _ => (panel.title.to_string(), whole_run),
            };
            draw_panel(area, &title, axis, window, &time, curves, panel.zero_line)?;
        }
        Ok(())
    })
}

/// The road's settings, the parameters changed from their start values, and how it was driven,
/// in one line.
fn subtitle(run: &Run) -> String {
    let mut settings: Vec<String> =
        run.road.settings().map(|s| format!("{} = {} {}", s.name, s.value, s.unit)).collect();
    let changed = run.parameters.iter().filter(|(v, x)| report::is_changed(v, *x));
    settings.extend(changed.map(|(v, x)| format!("{} = {}", v.name, v.show(*x))));
    let inputs = match run.input_mode {
        InputMode::Interpolate => "inputs interpolated over each step",
        InputMode::Hold => "inputs held over each step",
    };
    format!("{} · step {} s, {inputs}", settings.join(", "), run.step)
}

/// The bumps with a margin on either side, for a road that has bumps.
fn bumps_window(run: &Run) -> Option<(f64, f64)> {
    let edges = run.road.breakpoints();
    let (first, last) = (*edges.first()?, *edges.last()?);
    let margin = 0.5 * (last - first);
    Some(((first - margin).max(0.0), (last + margin).min(run.road.duration())))
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, figure::plotters::coord::Shift>,
    title: &str,
    axis: &str,
    (start, end): (f64, f64),
    time: &[f64],
    curves: &[(&Curve, Vec<f64>)],
    zero_line: bool,
) -> Result<(), String> {
    let shown = |i: &usize| (start..=end).contains(&time[*i]);
    // A margin below, so that no curve runs along the frame, and room above for the legend in the
    // upper right corner.
    let values = curves.iter().flat_map(|(_, values)| (0..values.len()).filter(shown).map(|i| values[i]));
    let (low, high) = padded_range(values.chain(zero_line.then_some(0.0)), 0.06, 0.3);
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 26))
        .margin(18)
        .x_label_area_size(58)
        .y_label_area_size(110)
        .build_cartesian_2d(start..end, low..high)
        .map_err(drawing)?;
    let tick = tick_label(high - low);
    house_style(&mut chart.configure_mesh())
        .x_desc("time t [s]")
        .y_desc(axis)
        .y_label_formatter(&tick)
        .draw()
        .map_err(drawing)?;
    if zero_line {
        let grey = RGBColor(110, 110, 110).stroke_width(2);
        chart.draw_series(DashedLineSeries::new([(start, 0.0), (end, 0.0)], 10, 6, grey)).map_err(drawing)?;
    }
    for (curve, values) in curves {
        let colour = curve.colour;
        let points = (0..time.len()).filter(shown).map(|i| (time[i], values[i]));
        chart
            .draw_series(LineSeries::new(points, colour.stroke_width(2)))
            .map_err(drawing)?
            .label(curve.legend)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 28, y)], colour.stroke_width(3)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(150, 150, 150))
        .label_font((FONT, 18))
        .draw()
        .map_err(drawing)
}
