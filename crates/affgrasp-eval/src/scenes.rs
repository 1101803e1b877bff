//! Benchmark scenes: a generated object turned into an orientation bin, its dense cloud, the true
//! A_t per point from the generator's part labels, and the grasp problem with the true O_t and D.

use crate::EvalError;
use affgrasp_constraints::ApproachConstraint;
use affgrasp_core::{ObjectClass, OrientationBin, Task};
use affgrasp_geometry::{rotate_about_z, sample_surface, SurfaceSamples, TriMesh};
use affgrasp_planner::{GraspProblem, PlannerError};

/// One scene.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The true class.
    pub class: ObjectClass,
    /// The task.
    pub task: Task,
    /// The generator's seed of the instance (also the sampling seed).
    pub instance_seed: u64,
    /// The true orientation the object was turned into.
    pub bin: OrientationBin,
    /// The problem with the true O_t and D.
    pub problem: GraspProblem,
    /// A_t per cloud point, from the generated object's face labels.
    pub affords: Vec<bool>,
}

/// The scene of `class` instance `instance_seed` turned into orientation `bin`, sampled with
/// `points` points, with approach cone half-angle `tolerance_deg`.
pub fn scene(
    class: ObjectClass,
    task: Task,
    instance_seed: u64,
    bin: OrientationBin,
    points: usize,
    tolerance_deg: f64,
) -> Result<Scene, EvalError> {
    let LabelledSamples { mesh, samples, affords } = labelled_samples(class, task, instance_seed, bin, points, instance_seed)?;
    let normals = samples
        .cloud
        .normals()
        .ok_or(PlannerError::InvalidInput { name: "samples", reason: "surface sampling returned no normals".into() })?;
    let allowed = GraspProblem::allowed_from_affordances(task, class, &affords)?;
    let approach = ApproachConstraint::new(class, task, bin, tolerance_deg)?;
    let problem = GraspProblem::new(samples.cloud.points().to_vec(), normals.to_vec(), allowed, Some(approach), mesh)?;
    Ok(Scene { class, task, instance_seed, bin, problem, affords })
}

/// A generated object turned into an orientation bin, sampled, with the generator's truth.
#[derive(Debug, Clone)]
pub struct LabelledSamples {
    /// The object's mesh, turned.
    pub mesh: TriMesh,
    /// Its dense cloud (with normals and face indices).
    pub samples: SurfaceSamples,
    /// A_t per sample: whether its face's part affords the task.
    pub affords: Vec<bool>,
}

/// `class` instance `instance_seed` turned into `bin`, sampled with `points` points drawn with
/// `sample_seed`, each labelled by whether its face's part affords `task`.
pub fn labelled_samples(
    class: ObjectClass,
    task: Task,
    instance_seed: u64,
    bin: OrientationBin,
    points: usize,
    sample_seed: u64,
) -> Result<LabelledSamples, EvalError> {
    let object = affgrasp_synth::generate(class, instance_seed)?;
    let mesh = rotate_about_z(&object.mesh, bin.angle_rad());
    let samples = sample_surface(&mesh, points, sample_seed)?;
    let labels = object.face_affordances();
    let affords = samples.faces.iter().map(|&f| labels[f as usize] == task.affordance()).collect();
    Ok(LabelledSamples { mesh, samples, affords })
}
