//! [`CnnModel`]: a loaded network, ready to run on binary grids.

use crate::card::{ModelCard, WeightsFormat};
use crate::fast::{Engine, Workspace};
use crate::onnx::architecture_from_onnx;
use crate::safetensors_import::weights_from_safetensors;
use crate::{Architecture, CnnError, NetworkWeights};
use std::path::Path;

/// A loaded AFF-CNN or CO-CNN.
///
/// Inputs are binary grids of `n³` bytes (0 or 1), indexed `(x·n + y)·n + z`: PyTorch's
/// `[N, 1, D, H, W]` input with `D = x`, `H = y`, `W = z` (z fastest).
#[derive(Debug, Clone)]
pub struct CnnModel {
    architecture: Architecture,
    weights: NetworkWeights,
    engine: Engine,
}

/// One head's probabilities for a batch of grids.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadOutput {
    /// The head's name ([`crate::HeadSpec::name`]).
    pub name: String,
    /// Its labels, in output order.
    pub labels: Vec<String>,
    /// `[grid][label]`, row-major: `probabilities[i * labels.len() + j]`.
    pub probabilities: Vec<f32>,
}

impl HeadOutput {
    /// Probabilities for grid `i`, in label order.
    pub fn row(&self, i: usize) -> &[f32] {
        &self.probabilities[i * self.labels.len()..(i + 1) * self.labels.len()]
    }
}

/// Every head's probabilities for a batch of grids, heads in architecture order.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchOutput {
    /// Grids in the batch (rows of every head's output).
    pub grids: usize,
    /// One output per head, in architecture order.
    pub heads: Vec<HeadOutput>,
}

impl BatchOutput {
    /// The head called `name`.
    pub fn head(&self, name: &str) -> Option<&HeadOutput> {
        self.heads.iter().find(|h| h.name == name)
    }
}

fn read(path: &Path) -> Result<Vec<u8>, CnnError> {
    std::fs::read(path).map_err(|source| CnnError::Io { path: path.to_path_buf(), source })
}

impl CnnModel {
    /// Checks `weights` against `architecture` and prepares the fast engine.
    pub fn new(architecture: Architecture, weights: NetworkWeights) -> Result<Self, CnnError> {
        // Re-gathering re-checks every shape and value, whoever built `weights`.
        let mut tensors = flat_tensors(&weights).into_iter();
        let weights = NetworkWeights::gather(&architecture, |slot| Ok(tensors.next().map(|values| (slot.shape.clone(), values))))?;
        let engine = Engine::new(&architecture, &weights)?;
        Ok(CnnModel { architecture, weights, engine })
    }

    /// Loads a model from a `.json` model card (with its safetensors or ONNX weights file beside
    /// it) or from a bare `.onnx` file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, CnnError> {
        let path = path.as_ref();
        match path.extension().and_then(|e| e.to_str()) {
            Some("json") => {
                let json = String::from_utf8(read(path)?).map_err(|_| CnnError::InvalidCard(format!("{} is not UTF-8", path.display())))?;
                let card = ModelCard::from_json(&json)?;
                let weights_path = path.parent().unwrap_or(Path::new("")).join(&card.weights.file);
                Self::from_card(&card, &read(&weights_path)?)
            }
            Some("onnx") => Self::from_onnx(&read(path)?),
            _ => Err(CnnError::UnknownModelFile { path: path.to_path_buf() }),
        }
    }

    /// A model from a parsed card and the bytes of its weights file (sha256 checked).
    pub fn from_card(card: &ModelCard, weights_file: &[u8]) -> Result<Self, CnnError> {
        card.verify_weights(weights_file)?;
        let arch = card.architecture.clone();
        let weights = match card.weights.format {
            WeightsFormat::Safetensors => weights_from_safetensors(&arch, weights_file)?,
            WeightsFormat::Onnx => {
                let (graph_arch, weights) = architecture_from_onnx(weights_file)?;
                check_same_network(&arch, &graph_arch)?;
                weights
            }
        };
        Self::new(arch, weights)
    }

    /// A model from the bytes of an ONNX file; see [`crate::onnx`] for the graphs it accepts.
    pub fn from_onnx(bytes: &[u8]) -> Result<Self, CnnError> {
        let (arch, weights) = architecture_from_onnx(bytes)?;
        Self::new(arch, weights)
    }

    /// The network's description.
    pub fn architecture(&self) -> &Architecture {
        &self.architecture
    }

    /// The checked weights the model runs.
    pub fn weights(&self) -> &NetworkWeights {
        &self.weights
    }

    /// Side length `n` of the input grids.
    pub fn grid_size(&self) -> usize {
        self.architecture.grid_size
    }

    /// Each head's probabilities for one grid, heads in architecture order.
    pub fn forward(&self, grid: &[u8]) -> Result<Vec<Vec<f32>>, CnnError> {
        self.engine.forward(grid, 0, &mut Workspace::default())
    }

    /// Runs a batch of grids in parallel on the current rayon pool. The results do not depend
    /// on the number of threads. Empty grids cost nothing (their output is precomputed).
    pub fn forward_batch<G: AsRef<[u8]> + Sync>(&self, grids: &[G]) -> Result<BatchOutput, CnnError> {
        let per_grid = self.engine.forward_many(grids)?;
        Ok(self.assemble(per_grid))
    }

    /// Like [`Self::forward_batch`] for grids stored back to back (`[N][n][n][n]`, e.g. a numpy
    /// array of shape `(N, n, n, n)` and dtype uint8).
    pub fn forward_stacked(&self, stacked: &[u8]) -> Result<BatchOutput, CnnError> {
        let voxels = self.architecture.grid_voxels();
        if !stacked.len().is_multiple_of(voxels) {
            return Err(CnnError::GridSize {
                index: stacked.len() / voxels,
                expected: voxels,
                found: stacked.len() % voxels,
                side: self.architecture.grid_size,
            });
        }
        let grids: Vec<&[u8]> = stacked.chunks_exact(voxels).collect();
        self.forward_batch(&grids)
    }

    fn assemble(&self, per_grid: Vec<Vec<Vec<f32>>>) -> BatchOutput {
        let heads = self
            .architecture
            .heads
            .iter()
            .enumerate()
            .map(|(h, spec)| HeadOutput {
                name: spec.name.clone(),
                labels: spec.labels.clone(),
                probabilities: per_grid.iter().flat_map(|g| g[h].iter().copied()).collect(),
            })
            .collect();
        BatchOutput { grids: per_grid.len(), heads }
    }
}

fn flat_tensors(w: &NetworkWeights) -> Vec<Vec<f32>> {
    let mut all = vec![w.conv1_weight.clone(), w.conv1_bias.clone(), w.conv2_weight.clone(), w.conv2_bias.clone()];
    for h in &w.heads {
        all.extend([h.fc1_weight.clone(), h.fc1_bias.clone(), h.fc2_weight.clone(), h.fc2_bias.clone()]);
    }
    all
}

/// The card's and the ONNX graph's networks must agree on everything but label names.
fn check_same_network(card: &Architecture, graph: &Architecture) -> Result<(), CnnError> {
    let mut relabelled = graph.clone();
    for (g, c) in relabelled.heads.iter_mut().zip(&card.heads) {
        if g.labels.len() == c.labels.len() {
            g.labels = c.labels.clone();
        }
    }
    if &relabelled != card {
        return Err(CnnError::InvalidCard(format!("the card describes {card:?} but the ONNX graph is {graph:?}")));
    }
    Ok(())
}
