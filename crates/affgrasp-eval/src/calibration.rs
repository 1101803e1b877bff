//! How far the CO-CNN's class probabilities can be believed: the temperature T
//! ([`ClassCalibration`]) fitted on the calibration split (instances never trained or tested on,
//! [`affgrasp_dataset::calibration_specs`]), and the expected calibration error before and after
//! it on the test split, with what the pipeline's "class uncertain" flag catches there.

use crate::classification::Prediction;
use affgrasp_detect::ClassCalibration;
use serde::Serialize;

/// Equal-width confidence bins of the expected calibration error (Guo et al. use 15).
pub const ECE_BINS: usize = 15;

/// The smallest probability taken into the log-likelihood.
const MIN_PROBABILITY: f64 = 1e-12;

/// The range T is searched in.
const TEMPERATURE_RANGE: (f64, f64) = (0.05, 20.0);

/// One set of predictions scored at one calibration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CalibrationScores {
    /// Samples scored.
    pub samples: usize,
    /// Share whose most probable class is the true one.
    pub accuracy: f64,
    /// Mean probability of the class read.
    pub mean_confidence: f64,
    /// Expected calibration error over [`ECE_BINS`] equal-width confidence bins: the
    /// sample-weighted mean of |accuracy − mean confidence| per bin (0: perfectly calibrated).
    pub ece: f64,
    /// Mean negative log-likelihood of the true class.
    pub nll: f64,
    /// Share read below the uncertainty threshold.
    pub uncertain_share: f64,
    /// Accuracy of the readings at or above it (`None` when there is none).
    pub accuracy_when_sure: Option<f64>,
    /// Accuracy of the readings below it (`None` when there is none).
    pub accuracy_when_uncertain: Option<f64>,
    /// The [`ECE_BINS`] confidence bins of (0, 1], lowest first: the reliability diagram.
    pub reliability: Vec<ReliabilityBin>,
}

/// One confidence bin of a reliability diagram.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReliabilityBin {
    /// Readings whose confidence falls in the bin.
    pub samples: usize,
    /// Share of them that are right (`None` for an empty bin).
    pub accuracy: Option<f64>,
    /// Their mean confidence (`None` for an empty bin).
    pub mean_confidence: Option<f64>,
}

/// A set of predictions scored as read and after temperature scaling.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CalibrationComparison {
    /// The CO-CNN's probabilities as they are (T = 1).
    pub raw: CalibrationScores,
    /// After temperature scaling with the fitted T.
    pub calibrated: CalibrationScores,
}

/// The class calibration of the shipped CO-CNN (`report.json`'s `class_calibration`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CalibrationReport {
    /// T, minimising the negative log-likelihood on the calibration split (three decimals).
    pub temperature: f64,
    /// The calibration split (full and partial views): where T was fitted.
    pub calibration_split: CalibrationComparison,
    /// The test split, full views.
    pub test_full: CalibrationComparison,
    /// The test split, partial views.
    pub test_partial: CalibrationComparison,
    /// The pipeline's uncertainty threshold the `uncertain_*` figures use
    /// ([`affgrasp_pipeline::PipelineConfig::uncertain_class_below`]).
    pub uncertain_below: f64,
}

/// The temperature that minimises the mean negative log-likelihood of `predictions` (golden-section
/// search over ln T, on which the likelihood is unimodal: it is convex in 1/T), to three decimals.
/// T = 1 when there is nothing to fit on.
pub fn fit_temperature(predictions: &[Prediction]) -> ClassCalibration {
    if predictions.is_empty() {
        return ClassCalibration::IDENTITY;
    }
    let nll = |ln_t: f64| mean_nll(predictions, calibration(ln_t.exp()));
    let (mut lo, mut hi) = (TEMPERATURE_RANGE.0.ln(), TEMPERATURE_RANGE.1.ln());
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
    let (mut fa, mut fb) = (nll(a), nll(b));
    for _ in 0..60 {
        if fa <= fb {
            hi = b;
            (b, fb) = (a, fa);
            a = hi - ratio * (hi - lo);
            fa = nll(a);
        } else {
            lo = a;
            (a, fa) = (b, fb);
            b = lo + ratio * (hi - lo);
            fb = nll(b);
        }
    }
    calibration((((lo + hi) / 2.0).exp() * 1000.0).round() / 1000.0)
}

fn calibration(temperature: f64) -> ClassCalibration {
    ClassCalibration::new(temperature).expect("the search stays inside the calibration's range")
}

fn mean_nll(predictions: &[Prediction], calibration: ClassCalibration) -> f64 {
    let total: f64 =
        predictions.iter().map(|p| -f64::from(calibration.apply(&p.class_probabilities)[p.class.index()]).max(MIN_PROBABILITY).ln()).sum();
    total / predictions.len() as f64
}

/// `predictions` scored with their probabilities tempered by `calibration`; a reading whose
/// probability is below `uncertain_below` counts as uncertain.
pub fn score(predictions: &[Prediction], calibration: ClassCalibration, uncertain_below: f64) -> CalibrationScores {
    let n = predictions.len();
    let readings: Vec<(f64, bool)> = predictions
        .iter()
        .map(|p| {
            let q = calibration.apply(&p.class_probabilities);
            (f64::from(q[p.predicted_class.index()]), p.predicted_class == p.class)
        })
        .collect();
    let share = |k: usize| if n == 0 { 0.0 } else { k as f64 / n as f64 };
    let accuracy_of = |sel: &[&(f64, bool)]| (!sel.is_empty()).then(|| sel.iter().filter(|r| r.1).count() as f64 / sel.len() as f64);
    let sure: Vec<&(f64, bool)> = readings.iter().filter(|r| r.0 >= uncertain_below).collect();
    let unsure: Vec<&(f64, bool)> = readings.iter().filter(|r| r.0 < uncertain_below).collect();
    let reliability = reliability(&readings);
    CalibrationScores {
        samples: n,
        accuracy: share(readings.iter().filter(|r| r.1).count()),
        mean_confidence: if n == 0 { 0.0 } else { readings.iter().map(|r| r.0).sum::<f64>() / n as f64 },
        ece: expected_calibration_error(&reliability, n),
        nll: if n == 0 { 0.0 } else { mean_nll(predictions, calibration) },
        uncertain_share: share(unsure.len()),
        accuracy_when_sure: accuracy_of(&sure),
        accuracy_when_uncertain: accuracy_of(&unsure),
        reliability,
    }
}

/// `predictions` scored raw and with `calibration`.
pub fn compare(predictions: &[Prediction], calibration: ClassCalibration, uncertain_below: f64) -> CalibrationComparison {
    CalibrationComparison {
        raw: score(predictions, ClassCalibration::IDENTITY, uncertain_below),
        calibrated: score(predictions, calibration, uncertain_below),
    }
}

/// (confidence, correct) readings in [`ECE_BINS`] equal-width bins of (0, 1] (a confidence of
/// exactly 0 falls in the first).
pub fn reliability(readings: &[(f64, bool)]) -> Vec<ReliabilityBin> {
    let mut bins = [(0usize, 0usize, 0.0f64); ECE_BINS]; // (count, correct, confidence sum)
    for &(confidence, correct) in readings {
        let b = ((confidence * ECE_BINS as f64).ceil() as usize).clamp(1, ECE_BINS) - 1;
        bins[b].0 += 1;
        bins[b].1 += usize::from(correct);
        bins[b].2 += confidence;
    }
    bins.iter()
        .map(|&(samples, correct, sum)| ReliabilityBin {
            samples,
            accuracy: (samples > 0).then(|| correct as f64 / samples as f64),
            mean_confidence: (samples > 0).then(|| sum / samples as f64),
        })
        .collect()
}

/// The expected calibration error of `samples` readings binned as `bins`: the sample-weighted
/// mean of |accuracy − mean confidence| over the bins; 0 for no reading.
pub fn expected_calibration_error(bins: &[ReliabilityBin], samples: usize) -> f64 {
    if samples == 0 {
        return 0.0;
    }
    bins.iter().filter_map(|b| Some(b.samples as f64 * (b.accuracy? - b.mean_confidence?).abs())).sum::<f64>() / samples as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use affgrasp_core::{ObjectClass, OrientationBin};

    fn prediction(truth: usize, probabilities: [f32; 10]) -> Prediction {
        let read = (0..10).fold(0, |b, i| if probabilities[i] > probabilities[b] { i } else { b });
        let bin = OrientationBin::new(0).unwrap();
        Prediction {
            class: ObjectClass::ALL[truth],
            orientation: bin,
            predicted_class: ObjectClass::ALL[read],
            predicted_orientation: bin,
            class_probabilities: probabilities,
        }
    }

    #[test]
    fn ece_is_the_weighted_gap_between_accuracy_and_confidence() {
        // Bin (0.8667, 0.9333]: two readings at 0.9, one right → |1 − 1.8| / 4; bin (0.4667, 0.5333]:
        // two at 0.5, both right → |2 − 1| / 4.
        let ece = |readings: &[(f64, bool)]| expected_calibration_error(&reliability(readings), readings.len());
        let readings = [(0.9, true), (0.9, false), (0.5, true), (0.5, true)];
        assert!((ece(&readings) - (0.8 + 1.0) / 4.0).abs() < 1e-12);
        assert_eq!(ece(&[(1.0, true), (1.0, true)]), 0.0);
        assert_eq!(ece(&[]), 0.0);
        let bins = reliability(&readings);
        assert_eq!(bins.len(), ECE_BINS);
        assert_eq!((bins[13].samples, bins[13].accuracy, bins[7].accuracy), (2, Some(0.5), Some(1.0)));
        assert_eq!(bins[0].accuracy, None, "an empty bin has no accuracy");
    }

    /// Readings that say 0.99 but are right 70 % of the time: T > 1 brings the confidence down to
    /// about the accuracy, and the ECE with it.
    #[test]
    fn an_over_confident_network_gets_a_temperature_above_one_that_lowers_its_ece() {
        let mut preds = Vec::new();
        for i in 0..100 {
            let truth = if i % 10 < 7 { 0 } else { 1 };
            let mut p = [0.01 / 9.0; 10];
            p[0] = 0.99;
            preds.push(prediction(truth, p));
        }
        let t = fit_temperature(&preds);
        assert!(t.temperature() > 1.5, "{}", t.temperature());
        let c = compare(&preds, t, 0.8);
        assert!(c.calibrated.ece < 0.05 && c.raw.ece > 0.25, "{c:?}");
        assert!((c.calibrated.mean_confidence - 0.7).abs() < 0.05, "{c:?}");
        assert_eq!(c.raw.accuracy, c.calibrated.accuracy, "the class read does not change");
        assert_eq!(c.calibrated.uncertain_share, 1.0);
        assert_eq!(c.raw.uncertain_share, 0.0);
    }

    #[test]
    fn a_calibrated_network_keeps_a_temperature_near_one() {
        // Right with probability 0.8 exactly as often as it says.
        let mut preds = Vec::new();
        for i in 0..100 {
            let mut p = [0.2 / 9.0; 10];
            p[0] = 0.8;
            preds.push(prediction(if i % 5 == 0 { 1 + i % 9 } else { 0 }, p));
        }
        let t = fit_temperature(&preds).temperature();
        assert!((0.9..1.1).contains(&t), "{t}");
        assert_eq!(fit_temperature(&[]), ClassCalibration::IDENTITY);
    }
}
