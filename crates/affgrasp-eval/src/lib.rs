//! The paper's evaluation and every benchmark, as typed reports with JSON and Markdown.
//!
//! * [`run_evaluation`] → [`EvalReport`]: thresholds chosen on training objects, affordance F1
//!   and ROC (Figs. 12, 16), class and orientation (Figs. 17, 18), the sliding windows, the real
//!   meshes; written as `report.json`, `report.md`, PNG plots and the pipeline's threshold file.
//!   [`evaluation_parts`], [`run_evaluation_part`] and [`assemble_evaluation`] are the same
//!   evaluation cut into parts that can run elsewhere (the Python package's Ray tasks).
//! * [`run_planner_benchmark`] → [`PlannerBenchReport`]: the planner alone on generated scenes
//!   with the true constraints, and the Fig. 19 ablations.
//! * [`run_grasp_benchmark`] → [`GraspBenchReport`]: the whole pipeline with the physics check on
//!   real meshes and on generated objects, with and without the task constraints.
//! * [`run_noise_benchmark`] → [`NoiseBenchReport`]: sensor noise and outliers against class,
//!   orientation, affordance F1, grasps found and held, on clouds of real meshes and generated
//!   objects (issue #19's curves).
//! * [`run_scene_benchmark`] → [`SceneBenchReport`]: the real meshes on the table seen by the
//!   virtual depth camera, segmented and grasped.
//! * [`FailureStage`]: where a grasping-benchmark run fell short (the failure taxonomy).
//! * [`TaskVerdict`]: the one rule by which every benchmark judges "task respected".
//! * The parts: [`affordance`], [`classification`], [`real_meshes`], [`windows`], [`metrics`],
//!   [`plots`], [`scenes`].

pub mod affordance;
mod bench_grasp;
mod bench_grasp_markdown;
mod bench_noise;
mod bench_noise_markdown;
mod bench_planner;
mod bench_scene;
pub mod calibration;
pub mod classification;
mod error;
mod evaluation;
mod evaluation_markdown;
mod evaluation_parts;
mod failure_stage;
pub mod metrics;
pub mod plots;
mod progress;
pub mod real_meshes;
mod report;
pub mod scenes;
mod stats;
mod task_respected;
pub mod windows;

pub use bench_grasp::{
    run_grasp_benchmark, ArmRates, BenchGrasp, BenchRunError, GeneratedGrasp, GeneratedSummary, GraspBenchConfig, GraspBenchReport,
    GraspBenchSettings, GraspBenchSummary, RealMeshGrasp, RealMeshSummary, GRASP_BENCH_REPORT_VERSION,
};
pub use bench_noise::{
    run_noise_benchmark, NoiseBenchConfig, NoiseBenchReport, NoiseBenchSummary, NoiseLevel, NoiseRates, NoiseRun, NoiseRunError,
    NoiseSource, NOISE_BENCH_REPORT_VERSION, NOISE_CLOUD_POINTS,
};
pub use bench_planner::{
    run_planner_benchmark, AblationSummary, ArmAblation, BenchRun, Constraints, PlannerBenchConfig, PlannerBenchReport,
};
pub use bench_scene::{run_scene_benchmark, SceneBenchReport, SceneBenchSummary, SceneRun, SceneRunError, SCENE_VIEWS};
pub use error::EvalError;
pub use evaluation::{
    assemble_evaluation, run_evaluation, AffordanceSection, ClassificationRow, EvalConfig, EvalModels, EvalReport, EvalSettings,
    EvalSummary, WindowSection, WindowsSection, EVAL_REPORT_VERSION,
};
pub use evaluation_parts::{evaluation_parts, run_evaluation_part, EvalPart, EvalPartResult, EvalPhase};
pub use failure_stage::{failure_table, FailureStage, FailureTable};
pub use progress::{NoProgress, Progress};
pub use report::Report;
pub use task_respected::TaskVerdict;
