//! Figures drawn with plotters: [`scene`] (obstacles and paths in an oblique 3D view with
//! top and side projections), [`convergence`] (best length per iteration, the paper's
//! Figs. 8 and 10) and [`track`] (joint angles, end-effector error and base attitude over
//! the time of a `host-sim track` run).
//!
//! A figure is drawn in memory twice, once into SVG text and once into an RGB buffer that
//! `png` encodes, so that drawing errors and file errors are told apart. Text is laid out
//! with DejaVu Sans embedded in the binary (plotters' `ab_glyph` font backend): no system
//! font is needed. Nothing here may panic the process: drawing errors are `CliError`s, and a
//! panic inside plotters is caught and reported as an internal error.

pub mod convergence;
pub mod motion;
pub mod scene;
pub mod track;
mod track_panels;

use crate::error::CliError;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::sync::OnceLock;

/// The font family every figure uses (registered from the embedded DejaVu Sans).
pub const FONT: &str = "sans-serif";

/// Colour of the improved colony.
pub const IMPROVED: RGBColor = RGBColor(31, 119, 180);
/// Colour of the classic colony.
pub const CLASSIC: RGBColor = RGBColor(214, 39, 40);
/// Colour of the grid optimum.
pub const OPTIMAL: RGBColor = RGBColor(44, 160, 44);
/// Colour of the smoothed (off-grid) path.
pub const SMOOTHED: RGBColor = RGBColor(148, 103, 189);
/// Colour of obstacle edges.
pub const OBSTACLE: RGBColor = RGBColor(80, 80, 80);

/// Something that draws itself on any plotters backend.
pub trait Figure {
    /// Size in pixels (the SVG's user units).
    fn size(&self) -> (u32, u32);
    /// Draws on `root` (already filled white).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// Formats any plotters error as a message.
pub fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Registers the embedded font once.
fn fonts() -> Result<(), CliError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular()).is_ok()
            && plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold()).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(CliError::internal("the embedded font could not be loaded"))
    }
}

/// Runs `f`, turning a panic into an internal error (and keeping its message off stderr).
fn guarded<T>(what: &str, f: impl FnOnce() -> Result<T, String>) -> Result<T, CliError> {
    fonts()?;
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
    std::panic::set_hook(hook);
    match result {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(CliError::internal(format!("drawing the {what}: {e}"))),
        Err(_) => Err(CliError::internal(format!(
            "drawing the {what}: the plotting library panicked"
        ))),
    }
}

/// The figure as an SVG document.
pub fn svg(what: &str, fig: &impl Figure) -> Result<String, CliError> {
    guarded(what, || {
        let mut out = String::new();
        {
            let root = SVGBackend::with_string(&mut out, fig.size()).into_drawing_area();
            root.fill(&WHITE).map_err(err)?;
            fig.draw(&root)?;
            root.present().map_err(err)?;
        }
        Ok(out)
    })
}

/// The figure as PNG bytes (8-bit RGB).
pub fn png(what: &str, fig: &impl Figure) -> Result<Vec<u8>, CliError> {
    let (w, h) = fig.size();
    let pixels = guarded(what, || {
        let mut buf = vec![0u8; w as usize * h as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            root.fill(&WHITE).map_err(err)?;
            fig.draw(&root)?;
            root.present().map_err(err)?;
        }
        Ok(buf)
    })?;
    let mut out = Vec::new();
    let mut enc = ::png::Encoder::new(&mut out, w, h);
    enc.set_color(::png::ColorType::Rgb);
    enc.set_depth(::png::BitDepth::Eight);
    enc.set_compression(::png::Compression::Best);
    enc.set_adaptive_filter(::png::AdaptiveFilterType::Adaptive);
    let encoded = enc
        .write_header()
        .and_then(|mut wr| wr.write_image_data(&pixels).and_then(|()| wr.finish()));
    encoded.map_err(|e| CliError::internal(format!("encoding the {what} as PNG: {e}")))?;
    Ok(out)
}

/// The house grid style: faint minor and light major lines, labels of `size` px and axis
/// names 2 px larger. One place, so every figure looks alike.
pub fn house_mesh<'a, 'b, X, Y, DB>(
    mesh: &'b mut plotters::chart::MeshStyle<'a, 'b, X, Y, DB>,
    size: u32,
) -> &'b mut plotters::chart::MeshStyle<'a, 'b, X, Y, DB>
where
    X: plotters::coord::ranged1d::Ranged,
    Y: plotters::coord::ranged1d::Ranged,
    DB: DrawingBackend,
{
    mesh.light_line_style(BLACK.mix(0.04))
        .bold_line_style(BLACK.mix(0.1))
        .label_style((FONT, size))
        .axis_desc_style((FONT, size + 2))
}

/// The house legend: the series labels at `position`, `size` pt, on a translucent white card
/// with a thin border (`margin` px from the plot's corner).
pub fn house_legend<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    margin: u32,
    size: u32,
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    CT: plotters::coord::CoordTranslate,
{
    chart
        .configure_series_labels()
        .position(position)
        .margin(margin)
        .label_font((FONT, size))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK.mix(0.4))
        .draw()
        .map_err(err)
}

/// A tick label: at most three decimals, without trailing zeros (`2`, `2.5`, `0.125`).
pub fn tick(v: &f64) -> String {
    let s = format!("{:.3}", v + 0.0); // `+ 0.0`: no "-0"
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// A `lo..hi` range padded by `pad` of its span on both sides (never empty).
pub fn padded(lo: f64, hi: f64, pad: f64) -> std::ops::Range<f64> {
    let (lo, hi) = if lo.is_finite() && hi.is_finite() && lo <= hi {
        (lo, hi)
    } else {
        (0.0, 1.0)
    };
    let scale = 1.0 + lo.abs().max(hi.abs());
    if hi - lo <= 1e-9 * scale {
        // One value: centre it in a band of 10 % of its magnitude.
        return (lo - 0.05 * scale)..(hi + 0.05 * scale);
    }
    let span = hi - lo;
    (lo - pad * span)..(hi + pad * span)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(&2.0), "2");
        assert_eq!(tick(&2.5), "2.5");
        assert_eq!(tick(&0.125), "0.125");
        assert_eq!(tick(&-0.0), "0");
        assert_eq!(tick(&-0.0001), "0");
        assert_eq!(tick(&20.0), "20");
    }

    #[test]
    fn padded_ranges_are_never_empty() {
        assert_eq!(padded(0.0, 10.0, 0.1), -1.0..11.0);
        let r = padded(5.0, 5.0, 0.1);
        assert!(r.start < 5.0 && r.end > 5.0);
        let r = padded(f64::NAN, 1.0, 0.0);
        assert!(r.start < r.end);
    }
}
