//! The JSON model card that accompanies a weights file.
//!
//! ```json
//! {
//!   "card_version": 1,
//!   "architecture": {
//!     "kind": "aff-cnn", "grid_size": 50,
//!     "conv1": {"channels": 32, "kernel": 5, "padding": 3}, "pool1": {"kernel": 4, "stride": 4},
//!     "conv2": {"channels": 64, "kernel": 5, "padding": 3}, "pool2": {"kernel": 4, "stride": 4},
//!     "pool_rounding": "ceil",
//!     "heads": [{"name": "affordance", "hidden": 64,
//!                "labels": ["cut", "poke", "pound", "pour", "support"]}]
//!   },
//!   "weights": {"file": "aff.safetensors", "format": "safetensors", "sha256": "<64 hex digits>"}
//! }
//! ```
//!
//! `weights.file` is relative to the card. With `"format": "onnx"` the weights come from an ONNX
//! graph, which must then describe the same architecture as the card.

use crate::{Architecture, CnnError};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// The only card version this crate reads.
pub const CARD_VERSION: u32 = 1;

/// Container format of a weights file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WeightsFormat {
    /// A safetensors file with PyTorch `state_dict` tensor names (`conv1.weight`, `<head>.fc1.bias`, ...).
    Safetensors,
    /// An ONNX model whose graph must match the card's architecture.
    Onnx,
}

/// Where the weights are and how to check them.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WeightsRef {
    /// Path of the weights file, relative to the card.
    pub file: String,
    /// The file's container format.
    pub format: WeightsFormat,
    /// Lower-case hex sha256 of the whole weights file.
    pub sha256: String,
}

/// A parsed model card.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelCard {
    /// The card format's version; must be [`CARD_VERSION`].
    pub card_version: u32,
    /// The network the weights are for.
    pub architecture: Architecture,
    /// The weights file.
    pub weights: WeightsRef,
}

impl ModelCard {
    /// Parses and checks a card (version, architecture, sha256 syntax).
    pub fn from_json(json: &str) -> Result<Self, CnnError> {
        let card: ModelCard = serde_json::from_str(json).map_err(|e| CnnError::InvalidCard(e.to_string()))?;
        if card.card_version != CARD_VERSION {
            return Err(CnnError::InvalidCard(format!("card_version {} is not supported (expected {CARD_VERSION})", card.card_version)));
        }
        card.architecture.dims()?;
        let hex = &card.weights.sha256;
        if hex.len() != 64 || !hex.bytes().all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b)) {
            return Err(CnnError::InvalidCard(format!("weights.sha256 {hex:?} is not 64 lower-case hex digits")));
        }
        Ok(card)
    }

    /// Fails unless `bytes` hash to the card's sha256.
    pub fn verify_weights(&self, bytes: &[u8]) -> Result<(), CnnError> {
        let found = sha256_hex(bytes);
        if found != self.weights.sha256 {
            return Err(CnnError::Sha256Mismatch { file: self.weights.file.clone(), expected: self.weights.sha256.clone(), found });
        }
        Ok(())
    }
}

/// Lower-case hex sha256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}
