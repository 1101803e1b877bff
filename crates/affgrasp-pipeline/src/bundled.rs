//! The weights, thresholds and class calibration in `assets/weights`, compiled into the library so that the CLI run
//! from anywhere and the Python wheel carry them (the robot models are bundled the same way by
//! `affgrasp_robot::bundled`).

use crate::{ClassCalibrationFile, PipelineConfig, PipelineError, ThresholdFile};
use affgrasp_cnn::{CnnModel, ModelCard};
use std::path::PathBuf;

const AFF_CARD: &str = include_str!("../../../assets/weights/aff_cnn.json");
const AFF_WEIGHTS: &[u8] = include_bytes!("../../../assets/weights/aff_cnn.safetensors");
const CO_CARD: &str = include_str!("../../../assets/weights/co_cnn.json");
const CO_WEIGHTS: &[u8] = include_bytes!("../../../assets/weights/co_cnn.safetensors");
const THRESHOLD: &str = include_str!("../../../assets/weights/affordance_threshold.json");
const CLASS_CALIBRATION: &str = include_str!("../../../assets/weights/class_calibration.json");

fn model(name: &str, card: &str, weights: &[u8]) -> Result<CnnModel, PipelineError> {
    let bad = |e: affgrasp_cnn::CnnError| PipelineError::File { path: PathBuf::from(format!("<bundled>/{name}")), reason: e.to_string() };
    let card = ModelCard::from_json(card).map_err(bad)?;
    CnnModel::from_card(&card, weights).map_err(bad)
}

/// The bundled AFF-CNN, CO-CNN and the default configuration with the bundled ε and class
/// temperature.
pub(crate) fn bundled_parts() -> Result<(CnnModel, CnnModel, PipelineConfig), PipelineError> {
    let threshold: ThresholdFile = serde_json::from_str(THRESHOLD)
        .map_err(|e| PipelineError::File { path: "<bundled>/affordance_threshold.json".into(), reason: e.to_string() })?;
    let calibration = ClassCalibrationFile::from_json(CLASS_CALIBRATION, "<bundled>/class_calibration.json".as_ref())?;
    let config = PipelineConfig {
        affordance_thresholds: threshold.epsilon,
        class_calibration: calibration.calibration().expect("checked by from_json"),
        ..PipelineConfig::default()
    };
    Ok((model("aff_cnn.json", AFF_CARD, AFF_WEIGHTS)?, model("co_cnn.json", CO_CARD, CO_WEIGHTS)?, config))
}
