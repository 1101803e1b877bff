#![doc = include_str!("../README.md")]

mod detect;
mod files;
mod models;
mod settings;

pub use settings::DEPTH_PNG_INFO;

/// Every target's name, as `fuzz/fuzz_targets/<name>.rs` and the corpus folders spell it.
pub const TARGETS: [&str; 16] = [
    "obj",
    "stl",
    "ply",
    "xyz",
    "npy",
    "model_card",
    "safetensors",
    "onnx",
    "urdf",
    "workcell",
    "threshold_file",
    "manifest",
    "camera_info",
    "camera_pose",
    "depth_png",
    "detect",
];

/// An unknown target name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownTarget(pub String);

impl std::fmt::Display for UnknownTarget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "no fuzz target `{}` (targets: {})", self.0, TARGETS.join(", "))
    }
}

impl std::error::Error for UnknownTarget {}

/// Runs target `name` on `data`. Panics only where the target finds a broken invariant.
pub fn run(name: &str, data: &[u8]) -> Result<(), UnknownTarget> {
    match name {
        "obj" => files::obj(data),
        "stl" => files::stl(data),
        "ply" => files::ply(data),
        "xyz" => files::xyz(data),
        "npy" => files::npy(data),
        "model_card" => models::model_card(data),
        "safetensors" => models::safetensors(data),
        "onnx" => models::onnx(data),
        "urdf" => settings::urdf(data),
        "workcell" => settings::workcell(data),
        "threshold_file" => settings::threshold_file(data),
        "manifest" => settings::manifest(data),
        "camera_info" => settings::camera_info(data),
        "camera_pose" => settings::camera_pose(data),
        "depth_png" => settings::depth_png(data),
        "detect" => detect::detect(data),
        other => return Err(UnknownTarget(other.to_string())),
    }
    Ok(())
}
