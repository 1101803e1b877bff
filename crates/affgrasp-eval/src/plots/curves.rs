//! Rates against a swept setting (the noise benchmark's curves): x is a short list of settings
//! drawn evenly spaced and labelled (σ = 0, 1, 2, 4 mm), y a rate in [0, 1], one curve per
//! measured quantity. A missing value (a rate of nothing) breaks its curve.

use super::canvas::{Canvas, WHITE};
use super::frame::{bad, draw_title, frame, legend, legend_size, title_width, unit, unit_y_axis, Area, Chart, Mark, GRID, INK, SERIES};
use super::text::{draw_text, Align};
use crate::EvalError;
use std::path::Path;

const PLOT: &str = "curves";
const LEFT: u32 = 70;
const TOP: u32 = 50;
const WIDTH: u32 = 520;
const HEIGHT: u32 = 360;
/// The legend sits right of the data area.
const LEGEND_GAP: u32 = 16;

/// One curve: its legend entry and one value per x setting (`None`: not measured there).
#[derive(Debug, Clone, Copy)]
pub struct Curve<'a> {
    /// The legend entry.
    pub name: &'a str,
    /// Rates in [0, 1], parallel to [`Curves::x_labels`].
    pub values: &'a [Option<f64>],
}

/// What a curves plot shows.
#[derive(Debug, Clone, Copy)]
pub struct Curves<'a> {
    /// Drawn centred at the top.
    pub title: &'a str,
    /// The x axis' title.
    pub x_title: &'a str,
    /// The y axis' title.
    pub y_title: &'a str,
    /// The settings along x, in order, at least two.
    pub x_labels: &'a [String],
    /// The curves, coloured by [`SERIES`] in order, so at most that many.
    pub curves: &'a [Curve<'a>],
}

/// Draws the curves. Errors when there are fewer than two settings, no curve, more curves than
/// colours, a curve whose length differs from the settings', or a value outside [0, 1].
pub fn render_curves(c: &Curves) -> Result<Chart, EvalError> {
    if c.x_labels.len() < 2 {
        return Err(bad(PLOT, format!("{} settings along x, at least 2 make a curve", c.x_labels.len())));
    }
    if c.curves.is_empty() || c.curves.len() > SERIES.len() {
        return Err(bad(PLOT, format!("{} curves, between 1 and {} can be told apart", c.curves.len(), SERIES.len())));
    }
    for curve in c.curves {
        if curve.values.len() != c.x_labels.len() {
            return Err(bad(PLOT, format!("curve {:?} has {} values for {} settings", curve.name, curve.values.len(), c.x_labels.len())));
        }
        for v in curve.values.iter().flatten() {
            unit(PLOT, curve.name, *v)?;
        }
    }
    let entries: Vec<(String, Mark)> =
        c.curves.iter().enumerate().map(|(k, curve)| (curve.name.to_string(), Mark::Curve(SERIES[k]))).collect();
    let (legend_w, legend_h) = legend_size(&entries);
    let content = LEFT + WIDTH + LEGEND_GAP + legend_w as u32 + 10;
    let width = content.max(title_width(c.title));
    let area = Area { left: LEFT + (width - content) / 2, top: TOP, width: WIDTH, height: HEIGHT };
    let mut canvas = Canvas::new(width, TOP + HEIGHT + 60, WHITE);
    draw_title(&mut canvas, c.title);
    unit_y_axis(&mut canvas, &area, c.y_title, 48);
    let n = c.x_labels.len();
    // Settings sit at the centres of n equal slots, so the first and last are off the frame.
    let x_of = |i: usize| (i as f64 + 0.5) / n as f64;
    for (i, label) in c.x_labels.iter().enumerate() {
        let x = area.px(x_of(i));
        canvas.fill_rect(x, i64::from(area.top), 1, i64::from(area.height), GRID);
        canvas.fill_rect(x, area.bottom(), 1, 5, INK);
        draw_text(&mut canvas, x, area.bottom() + 9, label, 1, INK, Align::Centre);
    }
    draw_text(&mut canvas, i64::from(area.left + area.width / 2), area.bottom() + 30, c.x_title, 1, INK, Align::Centre);
    for (k, curve) in c.curves.iter().enumerate() {
        let colour = SERIES[k];
        for i in 1..n {
            if let (Some(a), Some(b)) = (curve.values[i - 1], curve.values[i]) {
                canvas.line((area.px(x_of(i - 1)), area.py(a)), (area.px(x_of(i)), area.py(b)), 2, colour);
            }
        }
        for (i, v) in curve.values.iter().enumerate() {
            if let Some(v) = v {
                canvas.disc(area.px(x_of(i)), area.py(*v), 3, 0, colour);
            }
        }
    }
    frame(&mut canvas, &area);
    legend(&mut canvas, area.right() + i64::from(LEGEND_GAP), i64::from(area.top) + i64::from(area.height) / 2 - legend_h / 2, &entries);
    Ok(Chart { canvas, area })
}

/// [`render_curves`] written to `path` as PNG.
pub fn curves_png(path: &Path, c: &Curves) -> Result<(), EvalError> {
    render_curves(c)?.canvas.write_png(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels() -> Vec<String> {
        ["0", "1", "2"].map(String::from).to_vec()
    }

    #[test]
    fn each_value_is_drawn_at_its_setting_and_height_in_its_colour() {
        let values = [Some(1.0), None, Some(0.25)];
        let x = labels();
        let chart = render_curves(&Curves {
            title: "t",
            x_title: "σ",
            y_title: "rate",
            x_labels: &x,
            curves: &[Curve { name: "found", values: &values }],
        })
        .unwrap();
        let a = chart.area;
        assert_eq!(chart.canvas.pixel(a.px(0.5 / 3.0) as u32, a.py(1.0) as u32), Some(SERIES[0]));
        assert_eq!(chart.canvas.pixel(a.px(2.5 / 3.0) as u32, a.py(0.25) as u32), Some(SERIES[0]));
        // The missing middle value breaks the curve: nothing of it half-way up the middle slot.
        assert_ne!(chart.canvas.pixel(a.px(0.5) as u32, a.py(0.625) as u32), Some(SERIES[0]));
    }

    #[test]
    fn a_rate_outside_the_unit_range_or_a_ragged_curve_is_refused() {
        let x = labels();
        let high = [Some(1.5), Some(0.0), Some(0.0)];
        let short = [Some(0.5)];
        for values in [&high[..], &short[..]] {
            let err =
                render_curves(&Curves { title: "t", x_title: "x", y_title: "y", x_labels: &x, curves: &[Curve { name: "c", values }] });
            assert!(matches!(err, Err(EvalError::PlotData { .. })), "{err:?}");
        }
    }
}
