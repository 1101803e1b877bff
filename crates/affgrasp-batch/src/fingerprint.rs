//! What a row was computed with, as one hash: a rerun reuses a row only when nothing that shapes
//! it has changed.

use crate::BATCH_ROW_VERSION;
use affgrasp_cnn::CnnModel;
use affgrasp_pipeline::{Pipeline, PipelineConfig, GRASP_REPORT_VERSION};
use affgrasp_robot::ObjectPlacement;
use sha2::{Digest, Sha256};

/// sha256 (hex) over the row and report versions, both networks' architecture and weights, the
/// pipeline's parameters (its cancel flag aside), the object placement and whether logs are
/// written: [`settings_fingerprint`] of [`weights_digest`].
pub fn fingerprint(pipeline: &Pipeline, placement: Option<ObjectPlacement>, logs: bool) -> String {
    settings_fingerprint(&weights_digest(pipeline), pipeline.config(), placement, logs)
}

/// sha256 (hex) of both networks' architecture and weights: the costly part of
/// [`fingerprint`] (megabytes of weights), for a caller that computes many rows with one
/// pipeline to take once.
pub fn weights_digest(pipeline: &Pipeline) -> String {
    let mut hash = Sha256::new();
    let (aff, co) = pipeline.networks();
    for model in [aff, co] {
        hash_model(&mut hash, model);
    }
    hex(&hash.finalize())
}

/// [`fingerprint`] from a [`weights_digest`] already taken.
pub fn settings_fingerprint(weights_digest: &str, config: &PipelineConfig, placement: Option<ObjectPlacement>, logs: bool) -> String {
    let mut config = config.clone();
    config.planner.cancel = None;
    let text = format!(
        "row {BATCH_ROW_VERSION} report {GRASP_REPORT_VERSION}\nweights {weights_digest}\n{config:?}\n{placement:?}\nlogs {logs}\n"
    );
    sha256_hex(text.as_bytes())
}

/// Lower-case hex sha256 of `bytes`.
pub(crate) fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

fn hex(digest: &[u8]) -> String {
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

fn hash_model(hash: &mut Sha256, model: &CnnModel) {
    hash.update(format!("{:?}\n", model.architecture()));
    let w = model.weights();
    let mut tensors = vec![&w.conv1_weight, &w.conv1_bias, &w.conv2_weight, &w.conv2_bias];
    for head in &w.heads {
        tensors.extend([&head.fc1_weight, &head.fc1_bias, &head.fc2_weight, &head.fc2_bias]);
    }
    for tensor in tensors {
        hash.update((tensor.len() as u64).to_le_bytes());
        let bytes: Vec<u8> = tensor.iter().flat_map(|v| v.to_le_bytes()).collect();
        hash.update(&bytes);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fingerprint_changes_with_the_parameters_and_the_placement_only() {
        let pipeline = Pipeline::bundled().unwrap();
        let base = fingerprint(&pipeline, None, false);
        assert_eq!(base, fingerprint(&pipeline.clone(), None, false));
        assert_eq!(base, settings_fingerprint(&weights_digest(&pipeline), pipeline.config(), None, false));
        let mut config = pipeline.config().clone();
        config.planner_points += 1;
        assert_ne!(base, fingerprint(&pipeline.with_config(config).unwrap(), None, false));
        assert_ne!(base, fingerprint(&pipeline, Some(ObjectPlacement::new(0.5, 0.0, 0.0)), false));
        assert_ne!(base, fingerprint(&pipeline, None, true));
        let mut config = pipeline.config().clone();
        config.planner.cancel = Some(affgrasp_core::Cancel::new());
        assert_eq!(base, fingerprint(&pipeline.with_config(config).unwrap(), None, false), "a cancel flag is not a parameter");
    }
}
