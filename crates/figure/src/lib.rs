//! What the tools' figures share: an RGB canvas in memory that plotters draws on, with a font
//! compiled in (the `dejavu` crate) so that text renders on any machine, with or without system
//! fonts, encoded as PNG so that a figure is written like every other file.

use std::sync::OnceLock;

pub use plotters;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle, RGBColor};

/// The family the figures' text asks for; DejaVu Sans is registered under it.
pub const FONT: &str = "sans-serif";

/// Draws with `draw` on a white `width` × `height` canvas and returns it as PNG.
pub fn render_png(
    width: u32,
    height: u32,
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>) -> Result<(), String>,
) -> Result<Vec<u8>, String> {
    register_fonts()?;
    let mut pixels = vec![0; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(drawing)?;
        draw(&root)?;
        root.present().map_err(drawing)?;
    }
    encode_png(&pixels, width, height)
}

/// The smallest and the largest of `values` (NaNs ignored); (+∞, −∞) for no values at all.
pub fn extent(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)))
}

/// The span of `values` with margins `below` and `above` (fractions of the span), so that no point
/// sits on the frame; a flat signal gets a span of its own, and no values at all one around 0.
pub fn padded_range(values: impl Iterator<Item = f64>, below: f64, above: f64) -> (f64, f64) {
    let (low, high) = extent(values);
    let span = high - low;
    // No values at all gives an infinite negative span.
    if span.is_nan() || span <= 0.0 {
        let half = if low.is_finite() && low != 0.0 { low.abs() * 0.1 } else { 1.0 };
        let centre = if low.is_finite() { low } else { 0.0 };
        return (centre - half, centre + half);
    }
    (low - below * span, high + above * span)
}

/// Tick labels for an axis spanning `span`: enough decimals to tell about ten ticks apart, and no
/// "-0.00" for a rounding zero.
pub fn tick_label(span: f64) -> impl Fn(&f64) -> String {
    let decimals = (-(span / 10.0).log10().floor()).clamp(0.0, 9.0) as usize;
    let smallest = 0.5 * 10f64.powi(-(decimals as i32));
    move |v: &f64| format!("{:.decimals$}", if v.abs() < smallest { 0.0 } else { *v })
}

/// The tools' grid and label style: the font at readable sizes, light minor and grey major lines.
pub fn house_style<'a, 'b, X, Y, XT, YT, DB>(
    mesh: &'b mut plotters::chart::MeshStyle<'a, 'b, X, Y, DB>,
) -> &'b mut plotters::chart::MeshStyle<'a, 'b, X, Y, DB>
where
    X: plotters::coord::ranged1d::Ranged<ValueType = XT> + plotters::coord::ranged1d::ValueFormatter<XT>,
    Y: plotters::coord::ranged1d::Ranged<ValueType = YT> + plotters::coord::ranged1d::ValueFormatter<YT>,
    DB: DrawingBackend,
{
    mesh.label_style((FONT, 17))
        .axis_desc_style((FONT, 20))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(200, 200, 200))
}

/// A drawing error as the message the tools report.
pub fn drawing(error: impl std::fmt::Display) -> String {
    format!("drawing the figure: {error}")
}

fn encode_png(pixels: &[u8], width: u32, height: u32) -> Result<Vec<u8>, String> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    // Measured on these figures: ~130 kB where the defaults give ~1.5 MB, and quick even in a debug
    // build, where `Best` or adaptive filtering take seconds per figure.
    encoder.set_compression(png::Compression::Default);
    encoder.set_filter(png::FilterType::Up);
    let mut writer = encoder.write_header().map_err(|e| format!("encoding the figure: {e}"))?;
    writer.write_image_data(pixels).map_err(|e| format!("encoding the figure: {e}"))?;
    writer.finish().map_err(|e| format!("encoding the figure: {e}"))?;
    Ok(bytes)
}

fn register_fonts() -> Result<(), String> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            for (style, font) in [(FontStyle::Normal, dejavu::sans::regular()), (FontStyle::Bold, dejavu::sans::bold())]
            {
                register_font(FONT, style, font).map_err(|_| "the compiled-in DejaVu Sans is not a valid font")?;
            }
            Ok(())
        })
        .clone()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_ticks() {
        assert_eq!(padded_range([1.0, 3.0, 2.0].into_iter(), 0.5, 0.25), (0.0, 3.5));
        assert_eq!(padded_range([2.0].into_iter(), 0.1, 0.1), (1.8, 2.2));
        assert_eq!(padded_range(std::iter::empty(), 0.1, 0.1), (-1.0, 1.0));
        let tick = tick_label(0.05);
        assert_eq!((tick(&0.0123), tick(&-0.0001)), ("0.012".to_string(), "0.000".to_string()));
        assert_eq!(tick_label(500.0)(&123.4), "123");
    }

    #[test]
    fn a_drawing_becomes_a_png_of_its_size() {
        let png = render_png(64, 48, |root| {
            root.draw(&Text::new("x", (10, 10), (FONT, 12))).map_err(drawing)?;
            Ok(())
        })
        .unwrap();
        assert_eq!(png[..8], *b"\x89PNG\r\n\x1a\n");
        assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 64);
        assert_eq!(u32::from_be_bytes(png[20..24].try_into().unwrap()), 48);
    }
}
