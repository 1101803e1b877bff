//! The report's PNG plots: decodable, of the expected size, byte-for-byte reproducible, with
//! the data drawn where it should be, and typed errors for data that cannot be drawn.

use affgrasp_core::{ObjectClass, OrientationBin};
use affgrasp_eval::affordance::{AffordanceCounts, RocPoint};
use affgrasp_eval::calibration::{compare, fit_temperature, CalibrationReport};
use affgrasp_eval::classification::{report, Prediction};
use affgrasp_eval::plots::{
    bars_png, confusion_png, heat_colour, render_bars, render_confusion, render_roc, roc_png, write_report_plots, Bars, Canvas,
    ConfusionStyle, ReportPlots, Roc, RocCurve, BARS_HEIGHT, MUTED, ROC_SIDE, SERIES,
};
use affgrasp_eval::real_meshes::RealMeshResult;
use affgrasp_eval::ClassificationRow;
use affgrasp_eval::EvalError;
use std::path::{Path, PathBuf};

fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("plots").join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Width, height and RGB bytes of a PNG file; fails unless it is 8-bit RGB.
fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.color_type, info.bit_depth), (png::ColorType::Rgb, png::BitDepth::Eight));
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// The file decodes to exactly the canvas.
fn assert_decodes_to(path: &Path, canvas: &Canvas) {
    let (w, h, rgb) = decode(path);
    assert_eq!((w, h), (canvas.width(), canvas.height()));
    assert_eq!(rgb, canvas.rgb());
}

fn point(threshold: f32, fpr: f64, tpr: f64) -> RocPoint {
    RocPoint { threshold, tpr, fpr, youden_j: tpr - fpr }
}

/// A curve well above the diagonal except at its ends.
fn good_curve() -> Vec<RocPoint> {
    vec![point(0.0, 1.0, 1.0), point(0.3, 0.3, 0.9), point(0.5, 0.1, 0.6), point(1.0, 0.0, 0.0)]
}

/// Curves all ringed at `chosen`.
fn at<'a>(curves: &[(&'a str, &'a [RocPoint])], chosen: f32) -> Vec<RocCurve<'a>> {
    curves.iter().map(|&(name, points)| RocCurve { name, points, chosen }).collect()
}

fn roc<'a>(curves: &'a [RocCurve<'a>]) -> Roc<'a> {
    Roc { title: "ROC", curves, ring_label: "chosen ε", mark_youden: false }
}

fn is_data_error(r: Result<impl std::fmt::Debug, EvalError>) -> bool {
    matches!(r, Err(EvalError::PlotData { .. }))
}

#[test]
fn roc_png_decodes_and_repeats_byte_for_byte() {
    let dir = out_dir("roc");
    let curve = good_curve();
    let other = vec![point(0.0, 0.9, 1.0), point(0.5, 0.2, 0.7), point(1.0, 0.0, 0.1)];
    let curves: [(&str, &[RocPoint]); 2] = [("a", &curve), ("b", &other)];
    let curves = at(&curves, 0.5);
    let chart = render_roc(&roc(&curves)).unwrap();
    assert_eq!((chart.area.width, chart.area.height), (ROC_SIDE, ROC_SIDE));
    assert!(chart.canvas.width() >= chart.area.right() as u32 && chart.canvas.height() > chart.area.bottom() as u32);
    let (p1, p2) = (dir.join("one.png"), dir.join("two.png"));
    roc_png(&p1, &roc(&curves)).unwrap();
    roc_png(&p2, &roc(&curves)).unwrap();
    assert_decodes_to(&p1, &chart.canvas);
    assert_eq!(std::fs::read(&p1).unwrap(), std::fs::read(&p2).unwrap());
}

#[test]
fn roc_draws_the_chance_diagonal_the_curve_and_the_chosen_ring() {
    let curve = good_curve();
    let curves = at(&[("a", &curve)], 0.5);
    let chart = render_roc(&roc(&curves)).unwrap();
    let (c, a) = (&chart.canvas, &chart.area);
    let at = |x: f64, y: f64| c.pixel(a.px(x) as u32, a.py(y) as u32).unwrap();
    // The diagonal, sampled off the grid lines and away from the curve's ends.
    for k in 1..19 {
        let t = 0.025 + k as f64 * 0.05;
        assert_eq!(at(t, t), MUTED, "diagonal at {t}");
    }
    // The curve: its middle segment, between (0.1, 0.6) and (0.3, 0.9), and a marker off the ring.
    assert_eq!(at(0.2, 0.75), SERIES[0]);
    assert_eq!(at(0.3, 0.9), SERIES[0]);
    // The ring around the ε = 0.5 point (radius 7, 2 thick): 6 pixels left of it, where the curve isn't.
    let (x, y) = (a.px(0.1), a.py(0.6));
    assert_eq!(c.pixel((x - 6) as u32, y as u32), Some([0, 0, 0]));
    // Nothing drawn in the empty upper-left corner but the background (or grid).
    let corner = at(0.02, 0.98);
    assert!(corner == [255, 255, 255] || corner == affgrasp_eval::plots::GRID, "{corner:?}");
}

#[test]
fn each_roc_curve_is_ringed_at_its_own_threshold() {
    let curve = good_curve();
    let curves = [RocCurve { name: "a", points: &curve, chosen: 0.5 }, RocCurve { name: "b", points: &curve, chosen: 0.3 }];
    let chart = render_roc(&roc(&curves)).unwrap();
    let (c, a) = (&chart.canvas, &chart.area);
    // Rings (radius 7, 2 thick) around (0.1, 0.6) and (0.3, 0.9): 6 pixels left of each.
    for (fpr, tpr) in [(0.1, 0.6), (0.3, 0.9)] {
        assert_eq!(c.pixel((a.px(fpr) - 6) as u32, a.py(tpr) as u32), Some([0, 0, 0]), "ring at ({fpr}, {tpr})");
    }
    // No ring at ε = 0 (1, 1) or ε = 1 (0, 0) on either.
    let single = at(&[("a", &curve)], 0.5);
    let one = render_roc(&roc(&single)).unwrap();
    let (x, y) = (one.area.px(0.3), one.area.py(0.9));
    assert_ne!(one.canvas.pixel((x - 6) as u32, y as u32), Some([0, 0, 0]), "ringed only where chosen");
}

#[test]
fn the_largest_youden_j_is_marked_where_asked() {
    // good_curve's J: 0, 0.6 at ε = 0.3 (0.3, 0.9), 0.5 at ε = 0.5, 0.
    let curve = good_curve();
    let curves = at(&[("a", &curve)], 0.5);
    let centre = |mark_youden| {
        let chart = render_roc(&Roc { mark_youden, ..roc(&curves) }).unwrap();
        let (x, y) = (chart.area.px(0.3), chart.area.py(0.9));
        (chart.canvas.pixel(x as u32, y as u32), chart.canvas.pixel((x + 3) as u32, (y - 3) as u32))
    };
    assert_eq!(centre(true), (Some([0, 0, 0]), Some([0, 0, 0])), "a black square over the curve's marker");
    assert_eq!(centre(false).0, Some(SERIES[0]));
}

#[test]
fn roc_rejects_bad_input() {
    let curve = good_curve();
    let mut nan = good_curve();
    nan[1].tpr = f64::NAN;
    let mut out_of_range = good_curve();
    out_of_range[2].fpr = 1.5;
    let mut bad_threshold = good_curve();
    bad_threshold[0].threshold = f32::INFINITY;
    assert!(is_data_error(render_roc(&roc(&at(&[], 0.5)))));
    assert!(is_data_error(render_roc(&roc(&at(&[("empty", &[])], 0.5)))));
    assert!(is_data_error(render_roc(&roc(&at(&[("nan", &nan)], 0.5)))));
    assert!(is_data_error(render_roc(&roc(&at(&[("range", &out_of_range)], 0.5)))));
    assert!(is_data_error(render_roc(&roc(&at(&[("threshold", &bad_threshold)], 0.5)))));
    assert!(is_data_error(render_roc(&roc(&at(&[("a", &curve)], 0.4)))), "no point at the chosen ε");
    let other = [RocCurve { name: "a", points: &curve, chosen: 0.5 }, RocCurve { name: "b", points: &curve, chosen: 0.4 }];
    assert!(is_data_error(render_roc(&roc(&other))), "the second curve has no point at its ε");
    assert!(is_data_error(render_roc(&roc(&at(&[("a", &curve)], f32::NAN)))));
    let many: Vec<(&str, &[RocPoint])> = (0..7).map(|_| ("a", curve.as_slice())).collect();
    assert!(is_data_error(render_roc(&roc(&at(&many, 0.5)))), "more curves than colours");
}

#[test]
fn bars_fill_to_their_value_and_repeat() {
    let dir = out_dir("bars");
    let categories = vec!["cut".to_string()];
    let values = [Some(0.5)];
    let series: [(&str, &[Option<f64>]); 1] = [("full", &values)];
    let bars = Bars { title: "t", y_label: "F1", categories: &categories, series: &series };
    let chart = render_bars(&bars).unwrap();
    let (c, a) = (&chart.canvas, &chart.area);
    assert_eq!(a.height, BARS_HEIGHT);
    let x = a.left + a.width / 2;
    assert_eq!(c.pixel(x, a.py(0.25) as u32), Some(SERIES[0]), "inside the bar");
    assert_ne!(c.pixel(x, a.py(0.75) as u32), Some(SERIES[0]), "above the bar");
    let (p1, p2) = (dir.join("one.png"), dir.join("two.png"));
    bars_png(&p1, &bars).unwrap();
    bars_png(&p2, &bars).unwrap();
    assert_decodes_to(&p1, c);
    assert_eq!(std::fs::read(&p1).unwrap(), std::fs::read(&p2).unwrap());
}

#[test]
fn a_missing_bar_is_not_drawn_as_a_value() {
    let categories = vec!["cut".to_string(), "poke".to_string()];
    let full = [Some(1.0), None];
    let series: [(&str, &[Option<f64>]); 1] = [("full", &full)];
    let chart = render_bars(&Bars { title: "t", y_label: "F1", categories: &categories, series: &series }).unwrap();
    let (c, a) = (&chart.canvas, &chart.area);
    let column = |x: u32| (a.top..a.bottom() as u32).filter(|&y| c.pixel(x, y) == Some(SERIES[0])).count();
    assert!(column(a.left + a.width / 4) as u32 >= a.height - 2, "the full bar spans the area");
    assert_eq!(column(a.left + 3 * a.width / 4), 0, "no bar where there is no value");
}

#[test]
fn bars_reject_bad_input() {
    let categories = vec!["cut".to_string(), "poke".to_string()];
    let chart = |values: &[Option<f64>]| {
        let series: [(&str, &[Option<f64>]); 1] = [("s", values)];
        render_bars(&Bars { title: "t", y_label: "F1", categories: &categories, series: &series })
    };
    assert!(chart(&[Some(0.2), Some(0.3)]).is_ok());
    assert!(is_data_error(chart(&[Some(0.2)])), "one value for two categories");
    assert!(is_data_error(chart(&[Some(f64::NAN), Some(0.3)])));
    assert!(is_data_error(chart(&[Some(1.5), Some(0.3)])));
    assert!(is_data_error(render_bars(&Bars { title: "t", y_label: "F1", categories: &[], series: &[] })));
}

#[test]
fn confusion_cells_are_shaded_by_row_share_and_numbered() {
    let dir = out_dir("confusion");
    let labels: Vec<String> = ["a", "b", "c"].iter().map(|s| s.to_string()).collect();
    let counts = vec![vec![5, 0, 0], vec![1, 4, 0], vec![0, 0, 0]];
    let numbered = render_confusion("t", &labels, &counts, ConfusionStyle { numbers: true, label_every: 1 }).unwrap();
    let (c, a) = (&numbered.canvas, &numbered.area);
    assert_eq!(a.width, a.height);
    let cell = a.width / 3;
    assert_eq!(cell * 3, a.width);
    let corner = |i: u32, j: u32| c.pixel(a.left + j * cell + 1, a.top + i * cell + 1).unwrap();
    assert_eq!(corner(0, 0), heat_colour(1.0));
    assert_eq!(corner(0, 1), heat_colour(0.0));
    assert_eq!(corner(1, 0), heat_colour(0.2));
    assert_eq!(corner(1, 1), heat_colour(0.8));
    assert_eq!(corner(2, 2), heat_colour(0.0), "a row with no samples");
    assert_ne!(heat_colour(1.0), heat_colour(0.0));
    // The count "5" is written in white on the dark cell; without numbers the cell is plain.
    let white_in_cell = |c: &Canvas| {
        (0..cell)
            .flat_map(|dy| (0..cell).map(move |dx| (dx, dy)))
            .filter(|&(dx, dy)| c.pixel(a.left + dx, a.top + dy) == Some([255, 255, 255]))
            .count()
    };
    assert!(white_in_cell(c) > 5);
    let plain = render_confusion("t", &labels, &counts, ConfusionStyle { numbers: false, label_every: 1 }).unwrap();
    assert_eq!(plain.area, numbered.area);
    assert_eq!(white_in_cell(&plain.canvas), 0);

    let (p1, p2) = (dir.join("one.png"), dir.join("two.png"));
    confusion_png(&p1, "t", &labels, &counts, ConfusionStyle { numbers: true, label_every: 1 }).unwrap();
    confusion_png(&p2, "t", &labels, &counts, ConfusionStyle { numbers: true, label_every: 1 }).unwrap();
    assert_decodes_to(&p1, c);
    assert_eq!(std::fs::read(&p1).unwrap(), std::fs::read(&p2).unwrap());
}

#[test]
fn orientation_matrix_has_36_square_cells() {
    let labels: Vec<String> = (0..36).map(|b| format!("{}", b * 10)).collect();
    let counts: Vec<Vec<u64>> = (0..36).map(|i| (0..36).map(|j| u64::from(i == j) * 3).collect()).collect();
    let chart = render_confusion("orientation", &labels, &counts, ConfusionStyle { numbers: false, label_every: 3 }).unwrap();
    let a = chart.area;
    assert_eq!(a.width % 36, 0);
    let cell = a.width / 36;
    assert!(cell >= 8, "cells of {cell} px");
    // The diagonal is dark, the rest light.
    let mid = |i: u32, j: u32| chart.canvas.pixel(a.left + j * cell + cell / 2, a.top + i * cell + cell / 2).unwrap();
    assert_eq!(mid(17, 17), heat_colour(1.0));
    assert_eq!(mid(17, 18), heat_colour(0.0));
}

#[test]
fn confusion_rejects_bad_input() {
    let labels: Vec<String> = ["a", "b"].iter().map(|s| s.to_string()).collect();
    let style = ConfusionStyle { numbers: true, label_every: 1 };
    assert!(is_data_error(render_confusion("t", &labels, &[vec![1, 2]], style)), "one row for two labels");
    assert!(is_data_error(render_confusion("t", &labels, &[vec![1, 2], vec![3]], style)), "a short row");
    assert!(is_data_error(render_confusion("t", &[], &[], style)));
    assert!(is_data_error(render_confusion("t", &labels, &[vec![1, 2], vec![3, 4]], ConfusionStyle { numbers: true, label_every: 0 })));
}

#[test]
fn writing_into_a_missing_folder_is_an_io_error() {
    let curve = good_curve();
    let path = out_dir("missing").join("no/such/folder/roc.png");
    assert!(matches!(roc_png(&path, &roc(&at(&[("a", &curve)], 0.5))), Err(EvalError::PlotWrite { .. })));
}

#[test]
fn the_report_plots_are_all_written() {
    let dir = out_dir("report");
    // No object: every task lacks voxels (n/a bars) and every ROC point is (0, 0).
    let empty = AffordanceCounts::default().report(&[0.5; 5]).unwrap();
    let bin = |b| OrientationBin::new(b).unwrap();
    let preds = [
        Prediction {
            class: ObjectClass::Mug,
            orientation: bin(3),
            predicted_class: ObjectClass::Mug,
            predicted_orientation: bin(3),
            class_probabilities: [0.1; 10],
        },
        Prediction {
            class: ObjectClass::Knife,
            orientation: bin(20),
            predicted_class: ObjectClass::Pen,
            predicted_orientation: bin(21),
            class_probabilities: [0.1; 10],
        },
    ];
    let row = |train, test, report| ClassificationRow { train, test, report };
    let rows = vec![row("full", "full", report(&preds)), row("full", "partial", report(&preds[..1]))];
    let temperature = fit_temperature(&preds);
    let scored = compare(&preds, temperature, 0.8);
    let calibration = CalibrationReport {
        temperature: temperature.temperature(),
        calibration_split: scored.clone(),
        test_full: scored.clone(),
        test_partial: scored,
        uncertain_below: 0.8,
    };
    let mesh = |class: &str, predicted: &str, f1| RealMeshResult {
        file: format!("{class}/scan.ply"),
        class: class.into(),
        predicted_class: predicted.into(),
        class_correct: class == predicted,
        orientation_bin: Some(3),
        predicted_orientation_bin: 3,
        orientation_error_deg: Some(0.0),
        affordance_f1: f1,
        affordance_f1_without_class: f1,
    };
    let real = vec![mesh("knife", "knife", 0.4), mesh("spoon", "pen", 0.33)];
    let data = ReportPlots {
        affordance_full: &empty,
        affordance_partial: &empty,
        threshold_roc_train: &empty.roc,
        single_epsilon: 0.5,
        per_task_curves_train: &empty.per_task_curves,
        thresholds: &[0.5, 0.2, 0.5, 0.8, 0.8],
        classification: &rows,
        calibration: &calibration,
        real_meshes: &real,
    };
    let files = write_report_plots(&dir, &data).unwrap();
    let names: Vec<&str> = files.iter().map(|f| f.file.as_str()).collect();
    assert_eq!(
        names,
        [
            "roc.png",
            "roc_per_task.png",
            "affordance_f1.png",
            "confusion_class_full_full.png",
            "confusion_orientation_full_full.png",
            "confusion_class_full_partial.png",
            "confusion_orientation_full_partial.png",
            "class_reliability.png",
            "real_meshes_f1.png"
        ]
    );
    let without_meshes = ReportPlots { real_meshes: &[], ..data };
    assert_eq!(write_report_plots(&dir, &without_meshes).unwrap().last().unwrap().file, "class_reliability.png", "no real mesh, no plot");
    for f in &files {
        let (w, h, _) = decode(&dir.join(&f.file));
        assert!(w > 100 && h > 100, "{}: {w}×{h}", f.file);
        assert!(!f.caption.is_empty());
    }
    let bad_rows = vec![row("full views", "full", report(&preds))];
    let bad = ReportPlots { classification: &bad_rows, ..data };
    assert!(is_data_error(write_report_plots(&dir, &bad)), "a view name with a space");
    let no_curves = std::collections::BTreeMap::new();
    let bad_curves = ReportPlots { per_task_curves_train: &no_curves, ..data };
    assert!(is_data_error(write_report_plots(&dir, &bad_curves)), "no training curve per task");
    let bad = ReportPlots { thresholds: &[0.5, 0.25, 0.5, 0.8, 0.8], ..data };
    assert!(is_data_error(write_report_plots(&dir, &bad)), "poke's ε is no point of its curve");
}
