use crate::point_cloud::PointCloudMsg;
use crate::records::{ClassificationMsg, PlannerProgressMsg};
use crate::scene::SceneUpdateMsg;
use crate::schemas::{self, JsonSchema};
use crate::transforms::FrameTransformsMsg;
use crate::voxel_grid::VoxelGridMsg;
use crate::{Classification, FrameTransform, LogError, PlannerProgress, SceneEntity, VoxelGridLayout};
use affgrasp_geometry::io::AtomicFile;
use mcap::records::MessageHeader;
use mcap::{WriteOptions, Writer};
use nalgebra::Point3;
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::path::Path;

/// One topic's channel.
struct Channel {
    id: u16,
    schema_name: String,
    sequence: u32,
    last_ns: u64,
}

/// Writes an MCAP file of JSON-encoded messages, one typed method per message kind.
///
/// Every message is stamped with the caller's time `t_ns` (nanoseconds), used as log time, publish
/// time and the message's own `timestamp`; nothing reads the clock, so the same calls give the
/// same bytes. A topic's schema is fixed by its first message, and its times may not go back.
/// Chunks are uncompressed (no compression library, byte-identical output everywhere).
pub struct McapLogger<W: Write + Seek = AtomicFile> {
    writer: Option<Writer<W>>,
    schema_ids: BTreeMap<String, u16>,
    channels: BTreeMap<String, Channel>,
}

impl McapLogger<AtomicFile> {
    /// Starts the log file at `path`. It appears there, whole, at [`McapLogger::save`]; a logger
    /// dropped before (an error, an interrupted run) leaves any earlier file at `path` as it was.
    pub fn create(path: impl AsRef<Path>) -> Result<Self, LogError> {
        let path = path.as_ref();
        let file = AtomicFile::create(path).map_err(|source| LogError::Io { path: path.display().to_string(), source })?;
        Self::from_writer(file)
    }

    /// Ends the log (summary and footer) and gives the file its name.
    pub fn save(self) -> Result<(), LogError> {
        let file = self.finish()?;
        let path = file.target().display().to_string();
        file.commit().map_err(|source| LogError::Io { path, source })
    }
}

impl<W: Write + Seek> McapLogger<W> {
    /// Writes the log into `w` (e.g. a `Cursor<Vec<u8>>`).
    pub fn from_writer(w: W) -> Result<Self, LogError> {
        let writer = WriteOptions::new()
            .compression(None)
            .profile("")
            .create(w)
            .map_err(|source| LogError::Mcap { topic: String::new(), source })?;
        Ok(Self { writer: Some(writer), schema_ids: BTreeMap::new(), channels: BTreeMap::new() })
    }

    /// Points (`foxglove.PointCloud`, f32 x, y, z) with named per-point f32 fields such as
    /// per-task affordance scores; each field has one value per point.
    pub fn log_point_cloud(
        &mut self,
        topic: &str,
        t_ns: u64,
        frame_id: &str,
        points: &[Point3<f64>],
        fields: &[(&str, &[f64])],
    ) -> Result<(), LogError> {
        let msg = PointCloudMsg::new(t_ns, frame_id, points, fields)?;
        self.write(topic, t_ns, schemas::POINT_CLOUD, &msg)
    }

    /// A grid of cells (`foxglove.VoxelGrid`), each with the named f32 fields; values in
    /// [`VoxelGridLayout::index`] order.
    pub fn log_voxel_grid(
        &mut self,
        topic: &str,
        t_ns: u64,
        frame_id: &str,
        layout: &VoxelGridLayout,
        fields: &[(&str, &[f64])],
    ) -> Result<(), LogError> {
        let msg = VoxelGridMsg::new(t_ns, frame_id, layout, fields)?;
        self.write(topic, t_ns, schemas::VOXEL_GRID, &msg)
    }

    /// Entities of arrows, boxes, lines and labels (`foxglove.SceneUpdate`).
    pub fn log_scene(&mut self, topic: &str, t_ns: u64, entities: &[SceneEntity]) -> Result<(), LogError> {
        let msg = SceneUpdateMsg::new(t_ns, entities)?;
        self.write(topic, t_ns, schemas::SCENE_UPDATE, &msg)
    }

    /// Parent-to-child frame poses (`foxglove.FrameTransforms`), e.g. the hand's links.
    pub fn log_frame_transforms(&mut self, topic: &str, t_ns: u64, transforms: &[FrameTransform]) -> Result<(), LogError> {
        let msg = FrameTransformsMsg::new(t_ns, transforms)?;
        self.write(topic, t_ns, schemas::FRAME_TRANSFORMS, &msg)
    }

    /// The CO-CNN class and orientation (`affgrasp.Classification`).
    pub fn log_classification(&mut self, topic: &str, t_ns: u64, c: &Classification) -> Result<(), LogError> {
        let msg = ClassificationMsg::new(t_ns, c)?;
        self.write(topic, t_ns, schemas::CLASSIFICATION, &msg)
    }

    /// One planner iteration's best O(γ) (`affgrasp.PlannerProgress`).
    pub fn log_planner_progress(&mut self, topic: &str, t_ns: u64, p: &PlannerProgress) -> Result<(), LogError> {
        let msg = PlannerProgressMsg::new(t_ns, p)?;
        self.write(topic, t_ns, schemas::PLANNER_PROGRESS, &msg)
    }

    /// Any JSON value on a channel whose schema is `schema_name` with JSON schema `schema_text`.
    /// The schema text must be JSON; the value is not checked against it (the Python tests do that
    /// for every built-in kind).
    pub fn log_json(
        &mut self,
        topic: &str,
        t_ns: u64,
        schema_name: &str,
        schema_text: &str,
        value: &serde_json::Value,
    ) -> Result<(), LogError> {
        serde_json::from_str::<serde_json::Value>(schema_text)
            .map_err(|source| LogError::SchemaJson { name: schema_name.to_string(), source })?;
        self.write_with_schema(topic, t_ns, schema_name, schema_text, value)
    }

    /// Writes the summary and footer and hands back the underlying writer (flushed).
    pub fn finish(mut self) -> Result<W, LogError> {
        let mut writer = self.writer.take().ok_or(LogError::Finished)?;
        writer.finish().map_err(|source| LogError::Mcap { topic: String::new(), source })?;
        let mut inner = writer.into_inner();
        inner.flush().map_err(|source| LogError::Io { path: "<log writer>".into(), source })?;
        Ok(inner)
    }

    fn write<T: Serialize>(&mut self, topic: &str, t_ns: u64, schema: JsonSchema, msg: &T) -> Result<(), LogError> {
        self.write_with_schema(topic, t_ns, schema.name, schema.text, msg)
    }

    fn write_with_schema<T: Serialize>(
        &mut self,
        topic: &str,
        t_ns: u64,
        schema_name: &str,
        schema_text: &str,
        msg: &T,
    ) -> Result<(), LogError> {
        let writer = self.writer.as_mut().ok_or(LogError::Finished)?;
        let mcap_err = |source| LogError::Mcap { topic: topic.to_string(), source };
        if let Some(ch) = self.channels.get(topic) {
            if ch.schema_name != schema_name {
                return Err(LogError::TopicSchemaConflict {
                    topic: topic.to_string(),
                    existing: ch.schema_name.clone(),
                    requested: schema_name.to_string(),
                });
            }
            if t_ns < ch.last_ns {
                return Err(LogError::TimeWentBack { topic: topic.to_string(), time_ns: t_ns, previous_ns: ch.last_ns });
            }
        } else {
            let schema_id = match self.schema_ids.get(schema_name) {
                Some(&id) => id,
                None => {
                    let id = writer.add_schema(schema_name, "jsonschema", schema_text.as_bytes()).map_err(mcap_err)?;
                    self.schema_ids.insert(schema_name.to_string(), id);
                    id
                }
            };
            let id = writer.add_channel(schema_id, topic, "json", &BTreeMap::new()).map_err(mcap_err)?;
            self.channels.insert(topic.to_string(), Channel { id, schema_name: schema_name.to_string(), sequence: 0, last_ns: t_ns });
        }
        let data = serde_json::to_vec(msg).expect("messages hold only strings, finite numbers and arrays");
        let ch = self.channels.get_mut(topic).expect("channel was just ensured");
        let header = MessageHeader { channel_id: ch.id, sequence: ch.sequence, log_time: t_ns, publish_time: t_ns };
        writer.write_to_known_channel(&header, &data).map_err(mcap_err)?;
        ch.sequence = ch.sequence.wrapping_add(1);
        ch.last_ns = t_ns;
        Ok(())
    }
}
