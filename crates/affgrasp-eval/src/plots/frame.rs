//! What every chart shares: the data area and its mapping to pixels, the colours, unit-range
//! axes with ticks and grid lines, titles, a legend box, and the checks on input data.

use super::canvas::{Canvas, Rgb, WHITE};
use super::text::{cap_height, draw_text, draw_text_up, text_width, Align};
use crate::EvalError;

/// Colours of the data series, in order (the common ten-colour categorical palette's first six).
pub const SERIES: [Rgb; 6] = [[31, 119, 180], [255, 127, 14], [44, 160, 44], [214, 39, 40], [148, 103, 189], [140, 86, 75]];
/// Axis lines, ticks and labels.
pub const INK: Rgb = [40, 40, 40];
/// Grid lines behind the data.
pub const GRID: Rgb = [228, 228, 228];
/// Reference lines (the ROC's chance diagonal) and missing-value notes.
pub const MUTED: Rgb = [150, 150, 150];

/// The pixel rectangle the data is drawn in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Area {
    /// Column of the area's first pixel, from the image's left edge.
    pub left: u32,
    /// Row of the area's first pixel, from the image's top edge (rows grow downwards).
    pub top: u32,
    /// Width in pixels; x = 1 maps to column `left + width − 1`.
    pub width: u32,
    /// Height in pixels; y = 0 maps to row `top + height − 1`.
    pub height: u32,
}

impl Area {
    /// The column of `x` ∈ [0, 1] (0 at the left edge, 1 at the right).
    pub fn px(&self, x: f64) -> i64 {
        i64::from(self.left) + (x * f64::from(self.width - 1)).round() as i64
    }

    /// The row of `y` ∈ [0, 1] (0 at the bottom edge, 1 at the top).
    pub fn py(&self, y: f64) -> i64 {
        i64::from(self.top) + ((1.0 - y) * f64::from(self.height - 1)).round() as i64
    }

    /// The first column right of the area (`left + width`, exclusive).
    pub fn right(&self) -> i64 {
        i64::from(self.left + self.width)
    }

    /// The first row below the area (`top + height`, exclusive), where the x axis' ticks start.
    pub fn bottom(&self) -> i64 {
        i64::from(self.top + self.height)
    }
}

/// A rendered chart and where its data area lies (so callers and tests can find the data).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Chart {
    /// The whole image: title, axes, legend and data.
    pub canvas: Canvas,
    /// Where the data is drawn within it; [`Area::px`] and [`Area::py`] find a value's pixel.
    pub area: Area,
}

/// The error for data that cannot be plotted.
pub fn bad(plot: &str, reason: impl Into<String>) -> EvalError {
    EvalError::PlotData { plot: plot.to_string(), reason: reason.into() }
}

/// Checks that `v` is a finite number in [0, 1].
pub fn unit(plot: &str, what: &str, v: f64) -> Result<f64, EvalError> {
    if v.is_finite() && (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(bad(plot, format!("{what} = {v} is not in [0, 1]")))
    }
}

/// Title text scale and the top margin a title needs.
pub const TITLE_SCALE: i64 = 2;

/// The width a canvas needs for a title.
pub fn title_width(title: &str) -> u32 {
    (text_width(title, TITLE_SCALE) + 40) as u32
}

/// The title, centred at the top.
pub fn draw_title(canvas: &mut Canvas, title: &str) {
    draw_text(canvas, i64::from(canvas.width() / 2), 14, title, TITLE_SCALE, INK, Align::Centre);
}

/// Ticks, labels and grid lines for a [0, 1] y axis at every tenth, plus the axis title
/// turned upright `title_gap` pixels left of the area.
pub fn unit_y_axis(canvas: &mut Canvas, area: &Area, title: &str, title_gap: i64) {
    for k in 0..=10 {
        let y = area.py(f64::from(k) / 10.0);
        canvas.fill_rect(i64::from(area.left), y, i64::from(area.width), 1, GRID);
        canvas.fill_rect(i64::from(area.left) - 5, y, 5, 1, INK);
        draw_text(canvas, i64::from(area.left) - 8, y - cap_height(1) / 2, &format!("{:.1}", f64::from(k) / 10.0), 1, INK, Align::End);
    }
    draw_text_up(canvas, i64::from(area.left) - title_gap, i64::from(area.top + area.height / 2), title, 1, INK, Align::Centre);
}

/// Ticks, labels and grid lines for a [0, 1] x axis at every tenth, and the axis title below.
pub fn unit_x_axis(canvas: &mut Canvas, area: &Area, title: &str) {
    for k in 0..=10 {
        let x = area.px(f64::from(k) / 10.0);
        canvas.fill_rect(x, i64::from(area.top), 1, i64::from(area.height), GRID);
        canvas.fill_rect(x, area.bottom(), 1, 5, INK);
        draw_text(canvas, x, area.bottom() + 9, &format!("{:.1}", f64::from(k) / 10.0), 1, INK, Align::Centre);
    }
    draw_text(canvas, i64::from(area.left + area.width / 2), area.bottom() + 30, title, 1, INK, Align::Centre);
}

/// The frame around the data area, drawn last so the data never covers it.
pub fn frame(canvas: &mut Canvas, area: &Area) {
    canvas.outline_rect(i64::from(area.left) - 1, i64::from(area.top) - 1, i64::from(area.width) + 2, i64::from(area.height) + 2, INK);
}

/// How a legend entry is marked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// A line with a dot on it (a curve).
    Curve(Rgb),
    /// A thin line (a reference line).
    Line(Rgb),
    /// A ring (a marked point).
    Ring(Rgb),
    /// A filled square (a bar).
    Swatch(Rgb),
}

const ENTRY_HEIGHT: i64 = 16;
const MARK_WIDTH: i64 = 22;

/// The size of a legend box.
pub fn legend_size(entries: &[(String, Mark)]) -> (i64, i64) {
    let text = entries.iter().map(|(t, _)| text_width(t, 1)).max().unwrap_or(0);
    (6 + MARK_WIDTH + 8 + text + 8, ENTRY_HEIGHT * entries.len() as i64 + 8)
}

/// A boxed legend with its top-left corner at `(x, y)`.
pub fn legend(canvas: &mut Canvas, x: i64, y: i64, entries: &[(String, Mark)]) {
    let (w, h) = legend_size(entries);
    canvas.fill_rect(x, y, w, h, WHITE);
    canvas.outline_rect(x, y, w, h, MUTED);
    for (k, (label, mark)) in entries.iter().enumerate() {
        let cy = y + 4 + k as i64 * ENTRY_HEIGHT + ENTRY_HEIGHT / 2;
        let (x0, x1) = (x + 6, x + 6 + MARK_WIDTH);
        match *mark {
            Mark::Curve(c) => {
                canvas.line((x0, cy), (x1, cy), 2, c);
                canvas.disc((x0 + x1) / 2, cy, 3, 0, c);
            }
            Mark::Line(c) => canvas.line((x0, cy), (x1, cy), 1, c),
            Mark::Ring(c) => canvas.disc((x0 + x1) / 2, cy, 6, 2, c),
            Mark::Swatch(c) => canvas.fill_rect(x0 + 6, cy - 5, 10, 10, c),
        }
        draw_text(canvas, x1 + 8, cy - cap_height(1) / 2, label, 1, INK, Align::Start);
    }
}
