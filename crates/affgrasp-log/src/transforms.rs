use crate::time::Stamp;
use crate::wire::{quaternion, vector, Quat, Xyz};
use crate::LogError;
use nalgebra::Isometry3;
use serde::Serialize;

/// The pose of frame `child` in frame `parent` (e.g. a hand link in the palm frame).
#[derive(Debug, Clone, PartialEq)]
pub struct FrameTransform {
    /// The frame the pose is expressed in.
    pub parent: String,
    /// The frame whose pose it is.
    pub child: String,
    /// `child`'s pose in `parent`: maps `child` coordinates to `parent` coordinates (metres).
    pub pose: Isometry3<f64>,
}

#[derive(Serialize)]
struct FrameTransformMsg {
    timestamp: Stamp,
    parent_frame_id: String,
    child_frame_id: String,
    translation: Xyz,
    rotation: Quat,
}

/// `foxglove.FrameTransforms` in JSON encoding.
#[derive(Serialize)]
pub(crate) struct FrameTransformsMsg {
    transforms: Vec<FrameTransformMsg>,
}

impl FrameTransformsMsg {
    pub(crate) fn new(t_ns: u64, transforms: &[FrameTransform]) -> Result<Self, LogError> {
        let transforms = transforms
            .iter()
            .map(|t| {
                let what = format!("transform {} -> {}", t.parent, t.child);
                Ok(FrameTransformMsg {
                    timestamp: Stamp::from_nanos(t_ns),
                    parent_frame_id: t.parent.clone(),
                    child_frame_id: t.child.clone(),
                    translation: vector(&what, &t.pose.translation.vector)?,
                    rotation: quaternion(&what, &t.pose.rotation)?,
                })
            })
            .collect::<Result<_, LogError>>()?;
        Ok(Self { transforms })
    }
}
