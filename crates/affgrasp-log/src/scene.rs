//! Entities of a `foxglove.SceneUpdate`: arrows (approach direction, O_t normals), boxes, lines
//! (the approach cone D) and text labels.

use crate::time::Stamp;
use crate::wire::{finite, point, pose, vector, Color, Pose, Xyz, IDENTITY_POSE};
use crate::LogError;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use serde::Serialize;

/// An arrow from `tail` along `direction`; its total length is `|direction|`.
#[derive(Debug, Clone, PartialEq)]
pub struct Arrow {
    /// Where the arrow starts (metres, the entity's frame).
    pub tail: Point3<f64>,
    /// Where it points; its norm is the arrow's total length (metres).
    pub direction: Vector3<f64>,
    /// Diameter of the shaft (metres).
    pub shaft_diameter: f64,
    /// Length of the head (metres); capped at the arrow's length.
    pub head_length: f64,
    /// Diameter of the head's base (metres).
    pub head_diameter: f64,
    /// Fill colour.
    pub color: Color,
}

/// A box centred at `pose`'s origin with edge lengths `size` along its axes.
#[derive(Debug, Clone, PartialEq)]
pub struct Cuboid {
    /// The box's centre and axes in the entity's frame.
    pub pose: Isometry3<f64>,
    /// Edge lengths along the box's own x, y, z axes (metres).
    pub size: Vector3<f64>,
    /// Fill colour.
    pub color: Color,
}

/// How the points of a [`Polyline`] are joined (`foxglove.LineType`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineKind {
    /// Consecutive points joined.
    Strip = 0,
    /// Consecutive points joined and the last back to the first.
    Loop = 1,
    /// Point pairs (0-1, 2-3, ...) as separate segments.
    List = 2,
}

/// A line through `points` (in the entity's frame).
#[derive(Debug, Clone, PartialEq)]
pub struct Polyline {
    /// How consecutive points are joined.
    pub kind: LineKind,
    /// The vertices (metres, the entity's frame).
    pub points: Vec<Point3<f64>>,
    /// Thickness in metres.
    pub thickness: f64,
    /// Line colour.
    pub color: Color,
}

impl Polyline {
    /// Wireframe of a circular cone: `generators` segments from `apex` to the rim plus the rim
    /// itself, as one segment list. `axis` points from the apex into the cone; the cone's
    /// half-angle is `half_angle` radians and its slant edges are `length` long. Used for the
    /// approach cone D.
    pub fn cone(
        apex: Point3<f64>,
        axis: Vector3<f64>,
        half_angle: f64,
        length: f64,
        generators: usize,
        thickness: f64,
        color: Color,
    ) -> Result<Self, LogError> {
        let axis = unit("cone axis", &axis)?;
        finite("cone half-angle", half_angle)?;
        finite("cone length", length)?;
        if generators < 3 {
            return Err(LogError::FieldLength { field: "cone generators (at least 3)".into(), expected: 3, actual: generators });
        }
        let helper = if axis.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
        let u = axis.cross(&helper).normalize();
        let v = axis.cross(&u);
        let (s, c) = half_angle.sin_cos();
        let rim: Vec<Point3<f64>> = (0..generators)
            .map(|k| {
                let phi = std::f64::consts::TAU * k as f64 / generators as f64;
                apex + length * (c * axis + s * (phi.cos() * u + phi.sin() * v))
            })
            .collect();
        let mut points = Vec::with_capacity(4 * generators);
        for k in 0..generators {
            points.extend([apex, rim[k], rim[k], rim[(k + 1) % generators]]);
        }
        Ok(Self { kind: LineKind::List, points, thickness, color })
    }
}

/// A camera-facing text label centred at `position`.
#[derive(Debug, Clone, PartialEq)]
pub struct Label {
    /// The text's centre (metres, the entity's frame).
    pub position: Point3<f64>,
    /// What it says.
    pub text: String,
    /// Height of a line of text in metres.
    pub font_size: f64,
    /// Text colour.
    pub color: Color,
}

/// A named group of primitives in one frame; a later entity with the same `id` on the same topic
/// replaces it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SceneEntity {
    /// Names the entity on its topic: a later entity with the same id replaces it.
    pub id: String,
    /// The frame its primitives are given in (a [`crate::FrameTransform`] child, or the root).
    pub frame_id: String,
    /// Follow later changes of `frame_id`'s pose (Foxglove's `frame_locked`): for bodies that
    /// move, such as the simulated hand's links. `false` fixes the entity where its frame was
    /// at the message's time.
    pub frame_locked: bool,
    /// Arrows, e.g. the approach direction or contact normals.
    pub arrows: Vec<Arrow>,
    /// Boxes.
    pub cuboids: Vec<Cuboid>,
    /// Lines, e.g. the wireframe of the approach cone D.
    pub lines: Vec<Polyline>,
    /// Text labels.
    pub labels: Vec<Label>,
}

fn unit(what: &str, v: &Vector3<f64>) -> Result<Vector3<f64>, LogError> {
    vector(what, v)?;
    let n = v.norm();
    if n > 0.0 {
        Ok(v / n)
    } else {
        Err(LogError::NonFinite { what: format!("{what} length (must be > 0)"), value: n })
    }
}

#[derive(Serialize)]
struct ArrowMsg {
    pose: Pose,
    shaft_length: f64,
    shaft_diameter: f64,
    head_length: f64,
    head_diameter: f64,
    color: Color,
}

impl ArrowMsg {
    fn new(a: &Arrow) -> Result<Self, LogError> {
        let dir = unit("arrow direction", &a.direction)?;
        let length = a.direction.norm();
        // Foxglove arrows point along +x of their pose; turn +x onto the direction (a half turn
        // about z when they are opposite, where `rotation_between` has no unique answer).
        let rotation = UnitQuaternion::rotation_between(&Vector3::x(), &dir)
            .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI));
        let head_length = finite("arrow head length", a.head_length)?.clamp(0.0, length);
        Ok(Self {
            pose: pose("arrow pose", &Isometry3::from_parts(Translation3::from(a.tail.coords), rotation))?,
            shaft_length: length - head_length,
            shaft_diameter: finite("arrow shaft diameter", a.shaft_diameter)?,
            head_length,
            head_diameter: finite("arrow head diameter", a.head_diameter)?,
            color: a.color.checked("arrow")?,
        })
    }
}

#[derive(Serialize)]
struct CubeMsg {
    pose: Pose,
    size: Xyz,
    color: Color,
}

#[derive(Serialize)]
struct LineMsg {
    #[serde(rename = "type")]
    kind: u8,
    pose: Pose,
    thickness: f64,
    scale_invariant: bool,
    points: Vec<Xyz>,
    color: Color,
    colors: Vec<Color>,
    indices: Vec<u32>,
}

#[derive(Serialize)]
struct TextMsg {
    pose: Pose,
    billboard: bool,
    font_size: f64,
    scale_invariant: bool,
    color: Color,
    text: String,
}

#[derive(Serialize)]
struct KeyValue {
    key: String,
    value: String,
}

#[derive(Serialize)]
struct EntityMsg {
    timestamp: Stamp,
    frame_id: String,
    id: String,
    lifetime: Stamp,
    frame_locked: bool,
    metadata: Vec<KeyValue>,
    arrows: Vec<ArrowMsg>,
    cubes: Vec<CubeMsg>,
    spheres: [(); 0],
    cylinders: [(); 0],
    lines: Vec<LineMsg>,
    triangles: [(); 0],
    texts: Vec<TextMsg>,
    models: [(); 0],
}

/// `foxglove.SceneUpdate` in JSON encoding (no deletions; entities replace by id).
#[derive(Serialize)]
pub(crate) struct SceneUpdateMsg {
    deletions: [(); 0],
    entities: Vec<EntityMsg>,
}

impl SceneUpdateMsg {
    pub(crate) fn new(t_ns: u64, entities: &[SceneEntity]) -> Result<Self, LogError> {
        let entities = entities.iter().map(|e| entity(t_ns, e)).collect::<Result<_, _>>()?;
        Ok(Self { deletions: [], entities })
    }
}

fn entity(t_ns: u64, e: &SceneEntity) -> Result<EntityMsg, LogError> {
    let cubes = e
        .cuboids
        .iter()
        .map(|c| Ok(CubeMsg { pose: pose("box pose", &c.pose)?, size: vector("box size", &c.size)?, color: c.color.checked("box")? }))
        .collect::<Result<_, LogError>>()?;
    let lines = e
        .lines
        .iter()
        .map(|l| {
            Ok(LineMsg {
                kind: l.kind as u8,
                pose: IDENTITY_POSE,
                thickness: finite("line thickness", l.thickness)?,
                scale_invariant: false,
                points: l.points.iter().map(|p| point("line point", p)).collect::<Result<_, _>>()?,
                color: l.color.checked("line")?,
                colors: Vec::new(),
                indices: Vec::new(),
            })
        })
        .collect::<Result<_, LogError>>()?;
    let texts = e
        .labels
        .iter()
        .map(|t| {
            Ok(TextMsg {
                pose: Pose { position: point("label position", &t.position)?, ..IDENTITY_POSE },
                billboard: true,
                font_size: finite("label font size", t.font_size)?,
                scale_invariant: false,
                color: t.color.checked("label")?,
                text: t.text.clone(),
            })
        })
        .collect::<Result<_, LogError>>()?;
    Ok(EntityMsg {
        timestamp: Stamp::from_nanos(t_ns),
        frame_id: e.frame_id.clone(),
        id: e.id.clone(),
        lifetime: Stamp::ZERO,
        frame_locked: e.frame_locked,
        metadata: Vec::new(),
        arrows: e.arrows.iter().map(ArrowMsg::new).collect::<Result<_, _>>()?,
        cubes,
        spheres: [],
        cylinders: [],
        lines,
        triangles: [],
        texts,
        models: [],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arrow_pose_turns_plus_x_onto_direction() {
        for dir in [Vector3::new(0.0, 0.0, 2.0), Vector3::new(-1.0, 0.0, 0.0), Vector3::new(1.0, 1.0, 0.0)] {
            let a = Arrow {
                tail: Point3::origin(),
                direction: dir,
                shaft_diameter: 0.01,
                head_length: 0.5,
                head_diameter: 0.02,
                color: Color::rgb(1.0, 0.0, 0.0),
            };
            let m = ArrowMsg::new(&a).unwrap();
            let o = m.pose.orientation;
            let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(o.w, o.x, o.y, o.z));
            assert!((q * Vector3::x() - dir.normalize()).norm() < 1e-12, "{dir:?}");
            assert!((m.shaft_length + m.head_length - dir.norm()).abs() < 1e-12);
        }
    }

    #[test]
    fn cone_rim_points_make_the_half_angle_with_the_axis() {
        let axis = Vector3::new(0.0, 0.0, -1.0);
        let cone = Polyline::cone(Point3::new(0.0, 0.0, 1.0), axis, 0.3, 0.2, 8, 0.002, Color::rgb(0.0, 1.0, 0.0)).unwrap();
        assert_eq!(cone.points.len(), 32);
        for pair in cone.points.chunks(4) {
            let slant = pair[1] - pair[0];
            assert!((slant.norm() - 0.2).abs() < 1e-12);
            assert!((slant.normalize().dot(&axis).acos() - 0.3).abs() < 1e-12);
        }
    }

    #[test]
    fn zero_length_arrow_is_rejected() {
        let a = Arrow {
            tail: Point3::origin(),
            direction: Vector3::zeros(),
            shaft_diameter: 0.01,
            head_length: 0.0,
            head_diameter: 0.02,
            color: Color::rgb(1.0, 0.0, 0.0),
        };
        assert!(matches!(ArrowMsg::new(&a), Err(LogError::NonFinite { .. })));
    }
}
