//! Object classification and orientation estimation (paper Figs. 17 and 18).
//!
//! Orientation is scored only on classes that have one: bottle, can and wine glass are
//! rotationally symmetric, so their orientation bin is undefined and they are left out of the
//! orientation metrics. The error in degrees is the smallest angle between the true and the
//! predicted bin.
//!
//! Every sample is read both ways the detector can: as the pipeline does
//! ([`affgrasp_detect::classify`]: the mean over four quarter turns of the grid) and by the
//! paper's single forward pass, so that the gain of the quarter turns is measured and the paper's
//! inference stays comparable.

use crate::metrics::{ClassScores, Confusion};
use crate::progress::checkpoint;
use crate::{EvalError, Progress};
use affgrasp_cnn::CnnModel;
use affgrasp_core::{ObjectClass, OrientationBin};
use affgrasp_dataset::{make_sample, SampleParams, SampleSpec};
use affgrasp_detect::classify_readings;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Class and orientation results over a set of samples.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassificationReport {
    /// Class accuracy and support-weighted / macro precision, recall and F1 over all samples
    /// (Fig. 17).
    pub class: ClassScores,
    /// The class confusion matrix (rows true, columns predicted), labels in
    /// [`ObjectClass::ALL`] order: the heat map of Fig. 17.
    pub class_confusion: Confusion,
    /// Orientation-bin accuracy and averaged scores, over the samples of classes with a defined
    /// orientation only (Fig. 18). An exact bin match is required: a neighbouring bin counts as
    /// wrong here.
    pub orientation: ClassScores,
    /// The 36 × 36 orientation-bin confusion matrix, labelled by the bin's rotation about +z in
    /// degrees (`"0"`, `"10"`, …, `"350"`), over the same samples: the heat map of Fig. 18.
    pub orientation_confusion: Confusion,
    /// Mean angular error in degrees between true and predicted bin (0–180, a multiple of 10);
    /// 0 when no sample has a defined orientation.
    pub orientation_error_deg_mean: f64,
    /// Median of the same errors in degrees (the upper median for an even count); 0 when there
    /// is none.
    pub orientation_error_deg_median: f64,
    /// Share of orientation estimates within one bin (10°) of the truth.
    pub orientation_within_10_deg: f64,
}

/// One sample's truth and prediction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Prediction {
    /// The class the sample was generated as.
    pub class: ObjectClass,
    /// The orientation bin it was generated in (a rotation of 10°·bin about +z); meaningless,
    /// and ignored by [`report`], for rotationally symmetric classes.
    pub orientation: OrientationBin,
    /// The CO-CNN's class.
    pub predicted_class: ObjectClass,
    /// The CO-CNN's orientation bin.
    pub predicted_orientation: OrientationBin,
    /// The CO-CNN's class probabilities as read, uncalibrated, in [`ObjectClass::ALL`] order
    /// (what the class temperature is fitted and scored on: [`crate::calibration`]).
    pub class_probabilities: [f32; 10],
}

/// The predictions of a set of samples, read both ways (same order).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Predictions {
    /// As the pipeline classifies ([`affgrasp_detect::classify`]: four quarter turns).
    pub quarter_turns: Vec<Prediction>,
    /// One forward pass on the grid as it is (the paper's inference).
    pub single_pass: Vec<Prediction>,
}

/// Classifies every sample (in parallel), telling `progress` of each sample done.
pub fn predict(model: &CnnModel, specs: &[SampleSpec], params: &SampleParams, progress: &dyn Progress) -> Result<Predictions, EvalError> {
    let pairs: Vec<(Prediction, Prediction)> = specs
        .par_iter()
        .map(|spec| {
            checkpoint(progress)?;
            let sample = make_sample(spec, params)?;
            let r = classify_readings(model, &sample.grid)?;
            let prediction = |c: &affgrasp_detect::Classification| Prediction {
                class: spec.class,
                orientation: spec.orientation,
                predicted_class: c.class,
                predicted_orientation: c.orientation,
                class_probabilities: c.class_probabilities.as_slice().try_into().expect("a CO-CNN has ten classes (checked by classify)"),
            };
            progress.advance(1);
            Ok((prediction(&r.quarter_turns), prediction(&r.single_pass)))
        })
        .collect::<Result<_, EvalError>>()?;
    let (quarter_turns, single_pass) = pairs.into_iter().unzip();
    Ok(Predictions { quarter_turns, single_pass })
}

/// The metrics of a set of predictions.
pub fn report(predictions: &[Prediction]) -> ClassificationReport {
    let mut classes = Confusion::new(ObjectClass::ALL.iter().map(|c| c.name().to_string()).collect());
    let mut bins = Confusion::new((0..OrientationBin::COUNT).map(|b| format!("{}", b * 10)).collect());
    let mut errors = Vec::new();
    for p in predictions {
        classes.add(p.class.index(), p.predicted_class.index());
        if let Some(e) = p.orientation.error_deg(p.predicted_orientation, p.class) {
            bins.add(p.orientation.index(), p.predicted_orientation.index());
            errors.push(e);
        }
    }
    errors.sort_by(f64::total_cmp);
    let n = errors.len().max(1) as f64;
    ClassificationReport {
        class: classes.scores(),
        class_confusion: classes,
        orientation: bins.scores(),
        orientation_confusion: bins,
        orientation_error_deg_mean: errors.iter().sum::<f64>() / n,
        orientation_error_deg_median: crate::stats::upper_median(&errors).unwrap_or(0.0),
        orientation_within_10_deg: errors.iter().filter(|&&e| e <= 10.0).count() as f64 / n,
    }
}
