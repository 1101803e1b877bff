//! The JSON schemas embedded in the MCAP schema records (encoding `jsonschema`). The Foxglove ones
//! are written from Foxglove's published message definitions; the `affgrasp.*` ones are ours.

/// A named JSON schema for a channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct JsonSchema {
    /// Schema name, e.g. `foxglove.PointCloud`; Foxglove picks its panel renderer by this name.
    pub name: &'static str,
    /// The JSON schema text.
    pub text: &'static str,
}

macro_rules! schema {
    ($konst:ident, $name:literal) => {
        #[doc = concat!("`", $name, "`.")]
        pub const $konst: JsonSchema = JsonSchema { name: $name, text: include_str!(concat!("../schemas/", $name, ".json")) };
    };
}

schema!(POINT_CLOUD, "foxglove.PointCloud");
schema!(VOXEL_GRID, "foxglove.VoxelGrid");
schema!(SCENE_UPDATE, "foxglove.SceneUpdate");
schema!(FRAME_TRANSFORMS, "foxglove.FrameTransforms");
schema!(CLASSIFICATION, "affgrasp.Classification");
schema!(PLANNER_PROGRESS, "affgrasp.PlannerProgress");

/// Every built-in schema.
pub const ALL: [JsonSchema; 6] = [POINT_CLOUD, VOXEL_GRID, SCENE_UPDATE, FRAME_TRANSFORMS, CLASSIFICATION, PLANNER_PROGRESS];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_schema_is_json_titled_with_its_name() {
        for s in ALL {
            let v: serde_json::Value = serde_json::from_str(s.text).unwrap();
            assert_eq!(v["title"], s.name);
            assert_eq!(v["type"], "object");
        }
    }
}
