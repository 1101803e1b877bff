//! Confusion matrices as heat maps (paper Figs. 17 and 18): true labels down the side,
//! predicted labels along the bottom, each cell shaded by its share of its row (so classes
//! with fewer samples read the same as the rest), optionally with its count written in it.

use super::canvas::{Canvas, Rgb, WHITE};
use super::frame::{bad, draw_title, frame, title_width, Area, Chart, INK, MUTED};
use super::text::{cap_height, draw_text, draw_text_up, text_width, Align};
use crate::EvalError;
use std::path::Path;

const PLOT: &str = "confusion matrix";
/// The most labels a matrix may have.
pub const MAX_LABELS: usize = 256;
/// The data area aims at this side; cells are whole pixels, so it is a little smaller.
const TARGET_SIDE: u32 = 504;
const MIN_SIDE: u32 = 220;
const TOP: u32 = 50;
const COLOUR_BAR_WIDTH: u32 = 16;

/// How the cells and axes are labelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ConfusionStyle {
    /// Write each cell's count in it.
    pub numbers: bool,
    /// Name every `label_every`-th label on the axes (1: all of them).
    pub label_every: usize,
}

/// The shade of a cell holding `fraction` ∈ [0, 1] of its row: near-white to dark blue, through
/// a mid blue (piecewise linear, so equal steps look roughly equal).
pub fn heat_colour(fraction: f64) -> Rgb {
    const STOPS: [(f64, [f64; 3]); 3] = [(0.0, [247.0, 251.0, 255.0]), (0.5, [107.0, 174.0, 214.0]), (1.0, [8.0, 48.0, 107.0])];
    let f = if fraction.is_finite() { fraction.clamp(0.0, 1.0) } else { 0.0 };
    let (a, b) = if f <= STOPS[1].0 { (STOPS[0], STOPS[1]) } else { (STOPS[1], STOPS[2]) };
    let t = (f - a.0) / (b.0 - a.0);
    let mix = |i: usize| (a.1[i] + t * (b.1[i] - a.1[i])).round() as u8;
    [mix(0), mix(1), mix(2)]
}

/// Draws `counts[true][predicted]` over `labels`. The data area of the returned chart is the
/// matrix: cell `(i, j)` is the `area.width / n` square at row `i`, column `j`. Errors when
/// there are no labels or more than [`MAX_LABELS`], `counts` is not `n × n`, or
/// `label_every` is 0.
pub fn render_confusion(title: &str, labels: &[String], counts: &[Vec<u64>], style: ConfusionStyle) -> Result<Chart, EvalError> {
    let n = labels.len();
    if n == 0 || n > MAX_LABELS {
        return Err(bad(PLOT, format!("{n} labels, need 1 to {MAX_LABELS}")));
    }
    if counts.len() != n || counts.iter().any(|r| r.len() != n) {
        let shape: Vec<usize> = counts.iter().map(Vec::len).collect();
        return Err(bad(PLOT, format!("{n} labels but rows of lengths {shape:?}")));
    }
    if style.label_every == 0 {
        return Err(bad(PLOT, "label_every is 0"));
    }

    let widest_count = counts.iter().flatten().map(|c| text_width(&c.to_string(), 1)).max().unwrap_or(0) as u32;
    // Small matrices keep a side of at least MIN_SIDE, so the colour scale's caption fits beside it.
    let mut cell = (TARGET_SIDE / n as u32).clamp(2, 48).max(MIN_SIDE.div_ceil(n as u32));
    if style.numbers {
        cell = cell.max(widest_count + 6).max(cap_height(1) as u32 + 6);
    }
    let side = cell * n as u32;
    let shown: Vec<(usize, &String)> = labels.iter().enumerate().filter(|(i, _)| i % style.label_every == 0).collect();
    let label_w = shown.iter().map(|(_, l)| text_width(l, 1)).max().unwrap_or(0);
    // Column names lie flat when they fit between their ticks, otherwise they stand upright.
    let flat = label_w + 4 <= i64::from(cell) * style.label_every as i64;
    let column_h = if flat { cap_height(1) + 2 } else { label_w };
    // Left to right: axis title, row names, matrix, colour scale, its labels and caption.
    let left = 24 + 10 + label_w as u32 + 10;
    let scale_w = 20 + COLOUR_BAR_WIDTH + 6 + text_width("100%", 1) as u32 + 8 + 9 + 14;
    let content = left + side + scale_w;
    let width = content.max(title_width(title));
    // A title wider than the content: the content moves to the middle.
    let shift = (width - content) / 2;
    let area = Area { left: left + shift, top: TOP, width: side, height: side };
    let legend_left = area.right() + 20;
    let caption_left = legend_left + i64::from(COLOUR_BAR_WIDTH) + 6 + text_width("100%", 1) + 8;
    let height = (area.bottom() + 10 + column_h + 34) as u32;
    let mut canvas = Canvas::new(width, height, WHITE);
    draw_title(&mut canvas, title);

    let cell_i = i64::from(cell);
    for (i, row) in counts.iter().enumerate() {
        let total: u64 = row.iter().sum();
        for (j, &c) in row.iter().enumerate() {
            let fraction = if total == 0 { 0.0 } else { c as f64 / total as f64 };
            let (x, y) = (i64::from(area.left) + j as i64 * cell_i, i64::from(area.top) + i as i64 * cell_i);
            canvas.fill_rect(x, y, cell_i, cell_i, heat_colour(fraction));
            if style.numbers {
                let ink = if c == 0 {
                    MUTED
                } else if fraction > 0.55 {
                    WHITE
                } else {
                    INK
                };
                let text = c.to_string();
                let scale = if text_width(&text, 2) + 6 <= cell_i && cap_height(2) + 6 <= cell_i { 2 } else { 1 };
                draw_text(&mut canvas, x + cell_i / 2, y + (cell_i - cap_height(scale)) / 2, &text, scale, ink, Align::Centre);
            }
        }
    }
    frame(&mut canvas, &area);

    for &(i, label) in &shown {
        let centre = i as i64 * cell_i + cell_i / 2;
        // Rows: ticks and names on the left.
        let y = i64::from(area.top) + centre;
        canvas.fill_rect(i64::from(area.left) - 5, y, 4, 1, INK);
        draw_text(&mut canvas, i64::from(area.left) - 8, y - cap_height(1) / 2, label, 1, INK, Align::End);
        // Columns: ticks and names below.
        let x = i64::from(area.left) + centre;
        canvas.fill_rect(x, area.bottom() + 1, 1, 4, INK);
        if flat {
            draw_text(&mut canvas, x, area.bottom() + 8, label, 1, INK, Align::Centre);
        } else {
            draw_text_up(&mut canvas, x - cap_height(1) / 2, area.bottom() + 8, label, 1, INK, Align::End);
        }
    }
    draw_text_up(&mut canvas, i64::from(14 + shift), i64::from(area.top + side / 2), "true", 1, INK, Align::Centre);
    draw_text(&mut canvas, i64::from(area.left + side / 2), area.bottom() + 10 + column_h + 12, "predicted", 1, INK, Align::Centre);

    // The colour scale: share of the true label's samples, 100 % at the top.
    let bar_h = i64::from(side);
    for k in 0..bar_h {
        let f = if bar_h > 1 { 1.0 - k as f64 / (bar_h - 1) as f64 } else { 1.0 };
        canvas.fill_rect(legend_left, i64::from(area.top) + k, i64::from(COLOUR_BAR_WIDTH), 1, heat_colour(f));
    }
    canvas.outline_rect(legend_left - 1, i64::from(area.top) - 1, i64::from(COLOUR_BAR_WIDTH) + 2, bar_h + 2, INK);
    let text_x = legend_left + i64::from(COLOUR_BAR_WIDTH) + 6;
    draw_text(&mut canvas, text_x, i64::from(area.top), "100%", 1, INK, Align::Start);
    draw_text(&mut canvas, text_x, i64::from(area.top) + bar_h / 2 - cap_height(1) / 2, "50%", 1, INK, Align::Start);
    draw_text(&mut canvas, text_x, area.bottom() - cap_height(1), "0%", 1, INK, Align::Start);
    draw_text_up(&mut canvas, caption_left, i64::from(area.top + side / 2), "share of the true label's samples", 1, INK, Align::Centre);
    Ok(Chart { canvas, area })
}

/// [`render_confusion`] written to `path` as PNG.
pub fn confusion_png(path: &Path, title: &str, labels: &[String], counts: &[Vec<u64>], style: ConfusionStyle) -> Result<(), EvalError> {
    render_confusion(title, labels, counts, style)?.canvas.write_png(path)
}
