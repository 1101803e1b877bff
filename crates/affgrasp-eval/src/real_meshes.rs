//! The pipeline on the real meshes of `../shared/meshes/` (never trained on), reported per mesh.
//!
//! Each mesh's PLY carries a per-vertex affordance label; a surface sample takes the majority
//! label of its face's three vertices, and voxels take the majority label of their samples, as
//! for generated objects. The affordance scores are the pipeline's (the window votes corrected
//! by the class the CO-CNN reads, [`affgrasp_detect::ClassPrior`]), with the paper's beside them.

use crate::affordance::{AffordanceCounts, ClassReader};
use crate::EvalError;
use affgrasp_cnn::CnnModel;
use affgrasp_core::{ObjectClass, OrientationBin};
use affgrasp_detect::{accumulate_scores, accumulate_scores_given_class, window_probabilities};
use affgrasp_geometry::io::read_ply;
use affgrasp_geometry::{sample_surface, TriMesh, DENSE_SURFACE_POINTS};
use affgrasp_voxel::{voxel_labels, voxelize};
use serde::Serialize;
use std::path::Path;

/// One real mesh's results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RealMeshResult {
    /// The labelled PLY that was evaluated ([`ManifestEntry::labels`]), relative to the
    /// manifest's folder.
    pub file: String,
    /// The manifest's class name.
    pub class: String,
    /// The CO-CNN's class name (four quarter turns, as the pipeline reads it).
    pub predicted_class: String,
    /// Whether the two classes agree.
    pub class_correct: bool,
    /// The manifest's orientation bin (a rotation of 10°·bin about +z, `0..36`); `None` for
    /// rotationally symmetric classes.
    pub orientation_bin: Option<usize>,
    /// The CO-CNN's orientation bin, `0..36` (reported even for symmetric classes).
    pub predicted_orientation_bin: usize,
    /// The smallest angle between true and predicted bin in degrees (0–180); `None` where the
    /// orientation is undefined.
    pub orientation_error_deg: Option<f64>,
    /// Pooled F1 over the tasks its parts afford, each at its evaluation threshold (the
    /// pipeline's scores).
    pub affordance_f1: f64,
    /// The same for the paper's scores (the class unused), at their own thresholds.
    pub affordance_f1_without_class: f64,
}

/// Each task's ε (in [`affgrasp_core::Task::ALL`] order) for the two kinds of score.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RealMeshThresholds {
    /// For the pipeline's scores, the votes corrected by the class.
    pub with_class: [f32; 5],
    /// For the paper's scores.
    pub without_class: [f32; 5],
}

#[derive(serde::Deserialize)]
struct Manifest {
    meshes: Vec<ManifestEntry>,
}

/// One mesh of `manifest.json`; paths are relative to its folder.
#[derive(Debug, Clone, serde::Deserialize)]
pub struct ManifestEntry {
    /// The mesh (OBJ).
    pub file: String,
    /// The same mesh as PLY with a per-vertex affordance label.
    pub labels: String,
    /// The true class by name (`"mug"`, `"knife"`, …, as [`ObjectClass`] parses it).
    pub class: String,
    /// The true orientation bin, `0..36`; `None` for rotationally symmetric classes.
    pub orientation_bin: Option<u32>,
}

/// The entries of `dir/manifest.json`.
pub fn read_manifest(dir: &Path) -> Result<Vec<ManifestEntry>, EvalError> {
    let path = dir.join("manifest.json");
    let text = std::fs::read_to_string(&path).map_err(|e| EvalError::Manifest { path: path.clone(), reason: e.to_string() })?;
    parse_manifest(&text, &path)
}

/// The entries of a manifest's text; `path` names the file in error messages.
pub fn parse_manifest(text: &str, path: &Path) -> Result<Vec<ManifestEntry>, EvalError> {
    let manifest: Manifest =
        serde_json::from_str(text).map_err(|e| EvalError::Manifest { path: path.to_path_buf(), reason: e.to_string() })?;
    Ok(manifest.meshes)
}

/// Evaluates every mesh listed in `dir/manifest.json`, each task at its affordance threshold;
/// `classes` reads the class (and corrects the votes by it).
pub fn evaluate_real_meshes(
    dir: &Path,
    aff: &CnnModel,
    classes: &ClassReader<'_>,
    thresholds: &RealMeshThresholds,
    progress: &dyn crate::Progress,
) -> Result<Vec<RealMeshResult>, EvalError> {
    let manifest = read_manifest(dir)?;
    progress.phase("real meshes", manifest.len());
    manifest
        .iter()
        .map(|entry| {
            crate::progress::checkpoint(progress)?;
            let result = evaluate_one(dir, entry, aff, classes, thresholds);
            progress.advance(1);
            result
        })
        .collect()
}

fn evaluate_one(
    dir: &Path,
    entry: &ManifestEntry,
    aff: &CnnModel,
    classes: &ClassReader<'_>,
    thresholds: &RealMeshThresholds,
) -> Result<RealMeshResult, EvalError> {
    let class: ObjectClass = entry.class.parse()?;
    let ply = read_ply(dir.join(&entry.labels))?;
    let bad = |reason: &str| EvalError::Manifest { path: dir.join(&entry.labels), reason: reason.to_string() };
    let vertex_labels = ply.labels.clone().ok_or_else(|| bad("no per-vertex label"))?;
    let mesh = TriMesh::new(ply.points, ply.faces.ok_or_else(|| bad("no faces"))?)?;
    let samples = sample_surface(&mesh, DENSE_SURFACE_POINTS, 0)?;
    let point_labels: Vec<u8> = samples
        .faces
        .iter()
        .map(|&f| {
            let [a, b, c] = mesh.faces()[f as usize].map(|v| vertex_labels[v as usize]);
            if b == c {
                b
            } else {
                a
            }
        })
        .collect();
    let v = voxelize(&samples.cloud)?;
    let labels = voxel_labels(samples.cloud.points(), &point_labels, &v.transform)?;
    let votes = window_probabilities(aff, &v.grid)?;
    let (c, prior) = classes.read(&v.grid)?;
    let mut counts = AffordanceCounts::default();
    counts.add_object(&accumulate_scores_given_class(&votes, &prior), &v.grid, &labels);
    let mut counts_without_class = AffordanceCounts::default();
    counts_without_class.add_object(&accumulate_scores(&votes), &v.grid, &labels);
    let truth = entry.orientation_bin.map(OrientationBin::new).transpose()?;
    Ok(RealMeshResult {
        file: entry.labels.clone(),
        class: class.name().to_string(),
        predicted_class: c.class.name().to_string(),
        class_correct: c.class == class,
        orientation_bin: truth.map(|b| b.index()),
        predicted_orientation_bin: c.orientation.index(),
        orientation_error_deg: truth.and_then(|b| b.error_deg(c.orientation, class)),
        affordance_f1: counts.report(&thresholds.with_class)?.overall_f1,
        affordance_f1_without_class: counts_without_class.report(&thresholds.without_class)?.overall_f1,
    })
}
