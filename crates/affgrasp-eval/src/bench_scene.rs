//! The scene benchmark (issue #19): every real mesh of a manifest folder resting on the
//! workcell's table, seen by the virtual depth camera ([`affgrasp_geometry::render_depth`], a
//! structured-light sensor's errors) from [`SCENE_VIEWS`], the table found and the object cut out
//! of the scene ([`Observation::of_scene`]), then grasped for the first task its class affords.
//! Measured against ground truth: the segmentation's IoU with the points the object's own
//! surface returned, the class, a grasp found, and held with the task respected.

use crate::bench_grasp::{default_spot, judge, random_yaw, BenchGrasp, LabelledMesh};
use crate::progress::checkpoint;
use crate::real_meshes::read_manifest;
use crate::report::{create_dir, write_file};
use crate::stats::{fixed, rate};
use crate::{EvalError, Progress, Report};
use affgrasp_constraints::afforded_tasks;
use affgrasp_core::{ObjectClass, OrientationBin};
use affgrasp_geometry::io::load_mesh;
use affgrasp_geometry::{Intrinsics, Point, SensorNoise, TriMesh};
use affgrasp_pipeline::{sorted_json, Completion, GraspReport, GraspRequest, Observation, Pipeline, View};
use affgrasp_planner::ArmCheck;
use affgrasp_scene::{render_table_scene, segmentation_iou, CameraView, Pick, TableTop};
use serde::Serialize;
use std::path::Path;

/// The camera poses every object is seen from: (distance m, elevation °, azimuth °), the robot
/// on the −x side of the object at azimuth 180°.
pub const SCENE_VIEWS: [(f64, f64, f64); 3] = [(0.5, 60.0, 180.0), (0.7, 40.0, 135.0), (0.9, 20.0, 225.0)];

/// One scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneRun {
    /// The grasp and its verdict.
    #[serde(flatten)]
    pub run: BenchGrasp,
    /// The real mesh's file.
    pub object: String,
    /// The camera's distance (m), elevation and azimuth (°).
    pub view: [f64; 3],
    /// Points in the scene and returned by the object's own surface.
    pub scene_points: usize,
    /// Points the object's own surface returned.
    pub object_points: usize,
    /// The segmentation's intersection over union with them.
    pub iou: f64,
}

/// A scene the pipeline returned an error on (no object found on the table, a cloud it cannot
/// use, …): a scene without a grasp, counted in every rate, and the benchmark goes on.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneRunError {
    /// The real mesh's file.
    pub object: String,
    /// The camera's distance (m), elevation and azimuth (°).
    pub view: [f64; 3],
    /// The segmentation's IoU when the error came after it (`None`: the segmentation failed,
    /// counted as IoU 0).
    pub iou: Option<f64>,
    /// The pipeline's error, one line.
    pub error: String,
}

/// The headline numbers (`bench-scene --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneBenchSummary {
    /// Scenes run, those that ended in a pipeline error included.
    pub scenes: usize,
    /// Of those, scenes the pipeline returned an error on ([`SceneBenchReport::errors`]).
    pub errors: usize,
    /// Mean IoU.
    pub mean_iou: Option<f64>,
    /// Share of scenes segmented with IoU ≥ 0.9.
    pub iou_at_least_0_9: Option<f64>,
    /// Class right.
    pub class_correct: Option<f64>,
    /// A grasp found (held in physics: simulation in the loop).
    pub found: Option<f64>,
    /// Held through the whole protocol with the task respected.
    pub held_with_task: Option<f64>,
}

/// Everything the benchmark measured (`report.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneBenchReport {
    /// The headline numbers.
    pub summary: SceneBenchSummary,
    /// Every scene with a pipeline run.
    pub runs: Vec<SceneRun>,
    /// Every scene the pipeline returned an error on.
    pub errors: Vec<SceneRunError>,
    /// The reproducing command.
    pub command: String,
}

/// Runs the benchmark on the manifest in `meshes`, the sensor's noise seeded by `seed`.
pub fn run_scene_benchmark(pipeline: &Pipeline, meshes: &Path, seed: u64, progress: &dyn Progress) -> Result<SceneBenchReport, EvalError> {
    let manifest = if meshes.join("manifest.json").exists() { read_manifest(meshes)? } else { Vec::new() };
    progress.phase("scenes", manifest.len() * SCENE_VIEWS.len());
    let cell = &pipeline.robot().workcell;
    let table = TableTop { center_xy_m: cell.table.center_xy_m, size_xy_m: cell.table.size_xy_m, top_z_m: cell.table.top_z_m };
    let (mut runs, mut errors) = (Vec::new(), Vec::new());
    for (m, entry) in manifest.iter().enumerate() {
        let class: ObjectClass = entry.class.parse()?;
        let task = afforded_tasks(class)[0];
        let mesh = load_mesh(meshes.join(&entry.file))?;
        let labelled = LabelledMesh::read(meshes, entry)?;
        for (v, &(distance_m, elevation_deg, azimuth_deg)) in SCENE_VIEWS.iter().enumerate() {
            let placement = default_spot(pipeline, random_yaw(seed, 2_000_000 + (m * SCENE_VIEWS.len() + v) as u64));
            let pose = cell.object_pose(&placement, mesh.vertices()).map_err(affgrasp_pipeline::PipelineError::from)?;
            let world = TriMesh::new(mesh.vertices().iter().map(|p| pose * p).collect(), mesh.faces().to_vec())?;
            let view = CameraView { distance_m, elevation_deg, azimuth_deg };
            let noise_seed = seed ^ ((m * SCENE_VIEWS.len() + v) as u64) << 8;
            let scene = render_table_scene(
                &world,
                &table,
                &view,
                &Intrinsics::structured_light_vga(),
                &SensorNoise::structured_light(),
                noise_seed,
            )
            .map_err(affgrasp_pipeline::PipelineError::from)?;
            let camera = Point::from(scene.pose.translation.vector);
            checkpoint(progress)?;
            let view = [distance_m, elevation_deg, azimuth_deg];
            let mut iou = None;
            let attempt = (|| -> Result<affgrasp_pipeline::GraspRun, affgrasp_pipeline::PipelineError> {
                let (seen, segmented) =
                    Observation::of_scene(&scene.points, Some(&camera), Pick::Nearest, pipeline.config().shell_voxel, seed)?;
                iou = Some(segmentation_iou(&segmented.object().indices, &scene.on_object));
                // The physics check holds the true mesh, in the scene's object frame.
                let c = segmented.object().centroid;
                let to_object = nalgebra::Vector3::new(-c.x, -c.y, -segmented.table_z_m());
                let true_mesh = TriMesh::new(world.vertices().iter().map(|p| p + to_object).collect(), world.faces().to_vec())?;
                let observation = Observation { physical_mesh: true_mesh, ..pipeline.completed(&seen)? };
                pipeline.grasp(&observation, task, seed)
            })();
            let grasp = match attempt {
                Ok(grasp) => grasp,
                Err(e) => {
                    errors.push(SceneRunError { object: entry.file.clone(), view, iou, error: e.to_string() });
                    progress.advance(1);
                    continue;
                }
            };
            let iou = iou.expect("set once the segmentation succeeded");
            let request = GraspRequest { input: None, task, view: View::full(seed), seed, log: None, placement: Some(grasp.placement) };
            let report = GraspReport::new(&request, &grasp, 0.0, 0.0, grasp.timings.total_s);
            // Contacts are judged on the true mesh: from the scene's object frame to the mesh's.
            let to_mesh = pose.inverse() * grasp.object_pose;
            let on_part = |k: usize| grasp.grasp().is_some_and(|g| labelled.affords(&(to_mesh * g.targets[k].position), task));
            let bin = entry.orientation_bin.map(OrientationBin::new).transpose()?.unwrap_or(OrientationBin::nearest(0.0));
            // The true orientation in the scene's frame: the manifest's bin turned by the placement's yaw.
            let turned = OrientationBin::nearest(bin.angle_rad().to_degrees() + placement.yaw_deg);
            let task_respected = judge(&grasp, (class, task), on_part, turned, pipeline.config().approach_tolerance_deg)?;
            runs.push(SceneRun {
                run: BenchGrasp {
                    class_correct: report.class == class,
                    true_class: class,
                    arm_check: ArmCheck::InSearch,
                    task_respected,
                    report,
                },
                object: entry.file.clone(),
                view,
                scene_points: scene.points.len(),
                object_points: scene.on_object.iter().filter(|&&o| o).count(),
                iou,
            });
            progress.advance(1);
        }
    }
    // A scene that ended in an error is a scene without a grasp; its IoU is 0 when the
    // segmentation itself failed.
    let n = runs.len() + errors.len();
    let count = |f: &dyn Fn(&SceneRun) -> bool| runs.iter().filter(|r| f(r)).count();
    let error_ious: Vec<f64> = errors.iter().map(|e| e.iou.unwrap_or(0.0)).collect();
    let summary = SceneBenchSummary {
        scenes: n,
        errors: errors.len(),
        mean_iou: (n > 0).then(|| (runs.iter().map(|r| r.iou).sum::<f64>() + error_ious.iter().sum::<f64>()) / n as f64),
        iou_at_least_0_9: rate(count(&|r| r.iou >= 0.9) + error_ious.iter().filter(|&&i| i >= 0.9).count(), n),
        class_correct: rate(count(&|r| r.run.class_correct), n),
        found: rate(count(&|r| r.run.report.found), n),
        held_with_task: rate(count(&|r| r.run.held_with_task()), n),
    };
    Ok(SceneBenchReport {
        summary,
        runs,
        errors,
        command: format!("cargo run --release -- bench-scene --meshes {} --seed {seed}", meshes.display()),
    })
}

impl Report for SceneBenchReport {
    fn summary_json(&self) -> String {
        sorted_json(&self.summary, false)
    }

    fn to_markdown(&self) -> String {
        let s = &self.summary;
        let pct = |v: Option<f64>| fixed(v.map(|x| 100.0 * x), 0) + " %";
        let mut md = format!("# Scene benchmark\n\n`{}`\n\n", self.command);
        md += "| scenes | mean IoU | IoU ≥ 0.9 | class right | grasp found | held, task respected |\n|---|---|---|---|---|---|\n";
        md += &format!(
            "| {} | {} | {} | {} | {} | {} |\n\n",
            s.scenes,
            fixed(s.mean_iou, 3),
            pct(s.iou_at_least_0_9),
            pct(s.class_correct),
            pct(s.found),
            pct(s.held_with_task)
        );
        md += "| object | camera (m, elevation °, azimuth °) | scene points | object points | IoU | class | completed | found | reason |\n|---|---|---|---|---|---|---|---|---|\n";
        for r in &self.runs {
            md += &format!(
                "| {} | {}, {}, {} | {} | {} | {:.3} | {} | {} | {} | {} |\n",
                r.object,
                r.view[0],
                r.view[1],
                r.view[2],
                r.scene_points,
                r.object_points,
                r.iou,
                r.run.report.class,
                match r.run.report.scene.as_ref().and_then(|s| s.completion) {
                    Some(Completion::Revolved { .. }) => "revolved",
                    Some(Completion::Mirrored { .. }) => "mirrored",
                    None => "no",
                },
                if r.run.report.found { "yes" } else { "no" },
                r.run.report.reason
            );
        }
        for e in &self.errors {
            md += &format!(
                "| {} | {}, {}, {} | – | – | {} | – | – | no | error: {} |\n",
                e.object,
                e.view[0],
                e.view[1],
                e.view[2],
                e.iou.map_or("–".to_string(), |i| format!("{i:.3}")),
                e.error.replace('|', "\\|")
            );
        }
        md
    }

    fn write(&self, dir: &Path) -> Result<(), EvalError> {
        create_dir(dir)?;
        write_file(dir, "report.json", sorted_json(self, true))?;
        write_file(dir, "report.md", self.to_markdown())
    }
}
