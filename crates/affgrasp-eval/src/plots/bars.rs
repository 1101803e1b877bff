//! Grouped bars of scores in [0, 1] (paper Fig. 16: per-task affordance F1, full against
//! partial views): one group per category, one bar per series, the value written above it.

use super::canvas::{Canvas, WHITE};
use super::frame::{bad, draw_title, frame, legend, legend_size, title_width, unit, unit_y_axis, Area, Chart, Mark, INK, MUTED, SERIES};
use super::text::{cap_height, draw_text, text_width, Align};
use crate::EvalError;
use std::path::Path;

const PLOT: &str = "bars";
const BAR_WIDTH: u32 = 30;
const GROUP_GAP: u32 = 28;
const LEFT: u32 = 70;
const LEGEND_TOP: u32 = 40;
/// The most categories a chart may have.
pub const MAX_CATEGORIES: usize = 64;
/// Height of the data area in pixels.
pub const BARS_HEIGHT: u32 = 360;

/// A grouped bar chart.
#[derive(Debug, Clone, Copy)]
pub struct Bars<'a> {
    /// Drawn centred at the top; the image widens to fit it.
    pub title: &'a str,
    /// The y axis' title, drawn upright left of the [0, 1] axis (e.g. `"F1"`).
    pub y_label: &'a str,
    /// One group of bars per category, left to right.
    pub categories: &'a [String],
    /// `(name, values)`, one value per category; `None` where there is no value (drawn as "n/a").
    pub series: &'a [(&'a str, &'a [Option<f64>])],
}

/// Draws the chart. Errors when there is no category or series, more than
/// [`MAX_CATEGORIES`] categories or more series than colours, a series' length differs from
/// the number of categories, or a value is not in [0, 1].
pub fn render_bars(b: &Bars) -> Result<Chart, EvalError> {
    let n = b.categories.len();
    if n == 0 || b.series.is_empty() {
        return Err(bad(PLOT, "no category or no series"));
    }
    if n > MAX_CATEGORIES {
        return Err(bad(PLOT, format!("{n} categories, at most {MAX_CATEGORIES}")));
    }
    if b.series.len() > SERIES.len() {
        return Err(bad(PLOT, format!("{} series, at most {} can be told apart", b.series.len(), SERIES.len())));
    }
    for (name, values) in b.series {
        if values.len() != n {
            return Err(bad(PLOT, format!("series {name:?} has {} values for {n} categories", values.len())));
        }
        for (c, v) in b.categories.iter().zip(values.iter()) {
            if let Some(v) = v {
                unit(PLOT, &format!("{name} at {c}"), *v)?;
            }
        }
    }

    let bars_w = b.series.len() as u32 * BAR_WIDTH;
    // Wide enough for the bars and for the widest category name under them.
    let label_w = b.categories.iter().map(|c| text_width(c, 1)).max().unwrap_or(0) as u32;
    let group = (bars_w + GROUP_GAP).max(label_w + 10);
    let entries: Vec<(String, Mark)> =
        b.series.iter().enumerate().map(|(k, (name, _))| (name.to_string(), Mark::Swatch(SERIES[k]))).collect();
    let (legend_w, legend_h) = legend_size(&entries);
    // The legend sits between the title and the data, so bars reaching 1.0 never hide it; the
    // gap below it leaves room for the value written above a full bar.
    let data_w = n as u32 * group;
    let content = (LEFT + data_w + 20).max(LEFT + legend_w as u32 + 20);
    let width = content.max(title_width(b.title));
    // A title wider than the content: the content moves to the middle.
    let shift = (width - content) / 2;
    let area = Area { left: LEFT + shift, top: LEGEND_TOP + legend_h as u32 + 18, width: data_w, height: BARS_HEIGHT };
    let mut canvas = Canvas::new(width, area.top + BARS_HEIGHT + 50, WHITE);
    draw_title(&mut canvas, b.title);
    unit_y_axis(&mut canvas, &area, b.y_label, 48);

    for (s, (_, values)) in b.series.iter().enumerate() {
        for (g, v) in values.iter().enumerate() {
            let x = i64::from(area.left + g as u32 * group + (group - bars_w) / 2 + s as u32 * BAR_WIDTH);
            match v {
                Some(v) => {
                    let top = area.py(*v);
                    canvas.fill_rect(x + 1, top, i64::from(BAR_WIDTH) - 2, area.bottom() - top, SERIES[s]);
                    draw_text(
                        &mut canvas,
                        x + i64::from(BAR_WIDTH) / 2,
                        top - cap_height(1) - 4,
                        &format!("{v:.2}"),
                        1,
                        INK,
                        Align::Centre,
                    );
                }
                None => {
                    draw_text(&mut canvas, x + i64::from(BAR_WIDTH) / 2, area.bottom() - cap_height(1) - 4, "n/a", 1, MUTED, Align::Centre)
                }
            }
        }
    }
    for (g, c) in b.categories.iter().enumerate() {
        let centre = i64::from(area.left + g as u32 * group + group / 2);
        draw_text(&mut canvas, centre, area.bottom() + 10, c, 1, INK, Align::Centre);
    }
    frame(&mut canvas, &area);
    legend(&mut canvas, i64::from(area.left), i64::from(LEGEND_TOP), &entries);
    Ok(Chart { canvas, area })
}

/// [`render_bars`] written to `path` as PNG.
pub fn bars_png(path: &Path, b: &Bars) -> Result<(), EvalError> {
    render_bars(b)?.canvas.write_png(path)
}
