//! The ROC over the affordance threshold ε (paper Fig. 12): true against false positive rate
//! for each curve, the chance diagonal, and each curve's point at its chosen ε ringed.

use super::canvas::{Canvas, BLACK, WHITE};
use super::frame::{
    bad, draw_title, frame, legend, legend_size, title_width, unit, unit_x_axis, unit_y_axis, Area, Chart, Mark, MUTED, SERIES,
};
use crate::affordance::RocPoint;
use crate::EvalError;
use std::path::Path;

const PLOT: &str = "ROC";
/// Side of the square data area in pixels.
pub const ROC_SIDE: u32 = 500;
const LEFT: u32 = 70;
const TOP: u32 = 50;

/// Half the side of the square at a curve's largest Youden's J, in pixels.
const YOUDEN_HALF: i64 = 3;

/// Two thresholds closer than this are the same ε.
const SAME_THRESHOLD: f32 = 1e-6;

/// One curve of an ROC plot and the threshold ringed on it.
#[derive(Debug, Clone, Copy)]
pub struct RocCurve<'a> {
    /// The legend entry.
    pub name: &'a str,
    /// The curve's points in any order (drawn sorted by threshold); only their FPR, TPR and
    /// threshold are used, each rate in [0, 1].
    pub points: &'a [RocPoint],
    /// The ε to ring; one of the points must have this threshold (within 10⁻⁶).
    pub chosen: f32,
}

/// What an ROC plot shows: its title, its curves, and the legend entry of the rings (how the
/// thresholds were chosen).
#[derive(Debug, Clone, Copy)]
pub struct Roc<'a> {
    /// Drawn centred at the top; the image widens to fit it.
    pub title: &'a str,
    /// The curves, coloured by [`super::SERIES`] in order, so at most that many.
    pub curves: &'a [RocCurve<'a>],
    /// The legend entry of the rings, e.g. `"each task's ε (max F1)"`.
    pub ring_label: &'a str,
    /// Also mark each curve's point of largest Youden's J (the lowest threshold on ties) with a
    /// black square, for plots whose rings were chosen otherwise.
    pub mark_youden: bool,
}

/// Draws the ROC of each curve, its point at its chosen threshold ringed. Errors when there is
/// no curve, a curve has no point, a rate is not in [0, 1], a threshold is not finite, a curve
/// has no point at its chosen threshold, or there are more curves than colours.
pub fn render_roc(roc: &Roc) -> Result<Chart, EvalError> {
    let curves = roc.curves;
    if curves.is_empty() {
        return Err(bad(PLOT, "no curve"));
    }
    if curves.len() > SERIES.len() {
        return Err(bad(PLOT, format!("{} curves, at most {} can be told apart", curves.len(), SERIES.len())));
    }
    let mut sorted = Vec::with_capacity(curves.len());
    for RocCurve { name, points, chosen } in curves {
        if points.is_empty() {
            return Err(bad(PLOT, format!("curve {name:?} has no point")));
        }
        let mut pts = Vec::with_capacity(points.len());
        for p in points.iter() {
            if !p.threshold.is_finite() {
                return Err(bad(PLOT, format!("curve {name:?}: threshold {} is not finite", p.threshold)));
            }
            pts.push((p.threshold, unit(PLOT, &format!("{name} FPR"), p.fpr)?, unit(PLOT, &format!("{name} TPR"), p.tpr)?));
        }
        // Ordered by threshold, so the polyline runs from (1, 1) towards (0, 0) whatever the input order.
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let Some(ring) = pts.iter().find(|p| (p.0 - chosen).abs() < SAME_THRESHOLD).map(|p| (p.1, p.2)) else {
            return Err(bad(PLOT, format!("curve {name:?} has no point at its chosen threshold {chosen}")));
        };
        sorted.push((*name, pts, ring));
    }

    let title = roc.title;
    let content = LEFT + ROC_SIDE + 30;
    let width = content.max(title_width(title));
    let area = Area { left: LEFT + (width - content) / 2, top: TOP, width: ROC_SIDE, height: ROC_SIDE };
    let mut canvas = Canvas::new(width, TOP + ROC_SIDE + 60, WHITE);
    draw_title(&mut canvas, title);
    unit_y_axis(&mut canvas, &area, "true positive rate", 48);
    unit_x_axis(&mut canvas, &area, "false positive rate");
    canvas.line((area.px(0.0), area.py(0.0)), (area.px(1.0), area.py(1.0)), 1, MUTED);

    for (k, (_, pts, _)) in sorted.iter().enumerate() {
        let c = SERIES[k];
        for pair in pts.windows(2) {
            canvas.line((area.px(pair[0].1), area.py(pair[0].2)), (area.px(pair[1].1), area.py(pair[1].2)), 2, c);
        }
        for p in pts {
            canvas.disc(area.px(p.1), area.py(p.2), 3, 0, c);
        }
    }
    if roc.mark_youden {
        for (_, pts, _) in &sorted {
            let best = pts.iter().fold(&pts[0], |b, p| if p.2 - p.1 > b.2 - b.1 { p } else { b });
            canvas.fill_rect(area.px(best.1) - YOUDEN_HALF, area.py(best.2) - YOUDEN_HALF, 2 * YOUDEN_HALF + 1, 2 * YOUDEN_HALF + 1, BLACK);
        }
    }
    for (_, _, (fpr, tpr)) in &sorted {
        canvas.disc(area.px(*fpr), area.py(*tpr), 7, 2, BLACK);
    }
    frame(&mut canvas, &area);

    let mut entries: Vec<(String, Mark)> =
        sorted.iter().enumerate().map(|(k, (name, _, _))| (name.to_string(), Mark::Curve(SERIES[k]))).collect();
    entries.push(("chance".to_string(), Mark::Line(MUTED)));
    entries.push((roc.ring_label.to_string(), Mark::Ring(BLACK)));
    if roc.mark_youden {
        entries.push(("max Youden's J".to_string(), Mark::Swatch(BLACK)));
    }
    let (w, h) = legend_size(&entries);
    legend(&mut canvas, area.right() - w - 8, area.bottom() - h - 8, &entries);
    Ok(Chart { canvas, area })
}

/// [`render_roc`] written to `path` as PNG.
pub fn roc_png(path: &Path, roc: &Roc) -> Result<(), EvalError> {
    render_roc(roc)?.canvas.write_png(path)
}
