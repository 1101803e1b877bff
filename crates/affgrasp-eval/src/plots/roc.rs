//! The ROC over the affordance threshold ε (paper Fig. 12): true against false positive rate
//! for each curve, the chance diagonal, and the point at the chosen ε ringed on every curve.

use super::canvas::{Canvas, BLACK, WHITE};
use super::frame::{bad, draw_title, frame, legend, legend_size, title_width, unit, unit_x_axis, unit_y_axis, Area, Chart, Mark, MUTED, SERIES};
use crate::affordance::RocPoint;
use crate::EvalError;
use std::path::Path;

const PLOT: &str = "ROC";
/// Side of the square data area in pixels.
pub const ROC_SIDE: u32 = 500;
const LEFT: u32 = 70;
const TOP: u32 = 50;

/// Two thresholds closer than this are the same ε.
const SAME_THRESHOLD: f32 = 1e-6;

/// Draws the ROC of each `(name, points)` curve; the point of each curve whose threshold is
/// `chosen` is ringed. Errors when there is no curve, a curve has no point, a rate is not in
/// [0, 1], a threshold is not finite, no curve has a point at `chosen`, or there are more
/// curves than colours.
pub fn render_roc(curves: &[(&str, &[RocPoint])], chosen: f32) -> Result<Chart, EvalError> {
    if curves.is_empty() {
        return Err(bad(PLOT, "no curve"));
    }
    if curves.len() > SERIES.len() {
        return Err(bad(PLOT, format!("{} curves, at most {} can be told apart", curves.len(), SERIES.len())));
    }
    if !chosen.is_finite() {
        return Err(bad(PLOT, format!("chosen threshold {chosen} is not finite")));
    }
    let mut sorted = Vec::with_capacity(curves.len());
    for (name, points) in curves {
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
        sorted.push((*name, pts));
    }
    if !sorted.iter().any(|(_, pts)| pts.iter().any(|p| (p.0 - chosen).abs() < SAME_THRESHOLD)) {
        return Err(bad(PLOT, format!("no curve has a point at the chosen threshold {chosen}")));
    }

    let title = "ROC over the affordance threshold ε (Fig. 12)";
    let content = LEFT + ROC_SIDE + 30;
    let width = content.max(title_width(title));
    let area = Area { left: LEFT + (width - content) / 2, top: TOP, width: ROC_SIDE, height: ROC_SIDE };
    let mut canvas = Canvas::new(width, TOP + ROC_SIDE + 60, WHITE);
    draw_title(&mut canvas, title);
    unit_y_axis(&mut canvas, &area, "true positive rate", 48);
    unit_x_axis(&mut canvas, &area, "false positive rate");
    canvas.line((area.px(0.0), area.py(0.0)), (area.px(1.0), area.py(1.0)), 1, MUTED);

    for (k, (_, pts)) in sorted.iter().enumerate() {
        let c = SERIES[k];
        for pair in pts.windows(2) {
            canvas.line((area.px(pair[0].1), area.py(pair[0].2)), (area.px(pair[1].1), area.py(pair[1].2)), 2, c);
        }
        for p in pts {
            canvas.disc(area.px(p.1), area.py(p.2), 3, 0, c);
        }
    }
    for (_, pts) in &sorted {
        for p in pts.iter().filter(|p| (p.0 - chosen).abs() < SAME_THRESHOLD) {
            canvas.disc(area.px(p.1), area.py(p.2), 7, 2, BLACK);
        }
    }
    frame(&mut canvas, &area);

    let mut entries: Vec<(String, Mark)> = sorted.iter().enumerate().map(|(k, (name, _))| (name.to_string(), Mark::Curve(SERIES[k]))).collect();
    entries.push(("chance".to_string(), Mark::Line(MUTED)));
    entries.push((format!("chosen ε = {chosen:.1} (max Youden's J)"), Mark::Ring(BLACK)));
    let (w, h) = legend_size(&entries);
    legend(&mut canvas, area.right() - w - 8, area.bottom() - h - 8, &entries);
    Ok(Chart { canvas, area })
}

/// [`render_roc`] written to `path` as PNG.
pub fn roc_png(path: &Path, curves: &[(&str, &[RocPoint])], chosen: f32) -> Result<(), EvalError> {
    render_roc(curves, chosen)?.canvas.write_png(path)
}
