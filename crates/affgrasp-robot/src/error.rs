use std::path::PathBuf;
use thiserror::Error;

/// Everything that can go wrong loading a robot description or querying a robot model.
#[derive(Debug, Error)]
pub enum RobotError {
    /// The URDF file could not be read.
    #[error("cannot read URDF {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The text is not a URDF that urdf-rs can parse.
    #[error("cannot parse URDF {origin}: {reason}")]
    Parse { origin: String, reason: String },
    /// The description has no links at all.
    #[error("URDF {robot} has no links")]
    NoLinks { robot: String },
    /// Two links (or two joints) share a name.
    #[error("URDF {robot}: {what} name `{name}` is used twice")]
    DuplicateName { robot: String, what: &'static str, name: String },
    /// A joint names a parent or child link that the description does not define.
    #[error("URDF {robot}: joint `{joint}` refers to {role} link `{link}`, which does not exist")]
    MissingLink { robot: String, joint: String, role: &'static str, link: String },
    /// A link is the child of two joints.
    #[error("URDF {robot}: link `{link}` is the child of both `{first}` and `{second}`")]
    MultipleParents { robot: String, link: String, first: String, second: String },
    /// The joints form a loop, so the links are not a tree.
    #[error("URDF {robot}: the joints form a cycle through link `{link}`")]
    JointCycle { robot: String, link: String },
    /// More than one link has no parent: the description is several disconnected trees.
    #[error("URDF {robot}: several root links ({roots:?}); expected exactly one")]
    MultipleRoots { robot: String, roots: Vec<String> },
    /// A mimic tag names a joint that does not exist, is fixed, or itself mimics another joint.
    #[error("URDF {robot}: joint `{joint}` mimics `{target}`, which {reason}")]
    BadMimicTarget { robot: String, joint: String, target: String, reason: &'static str },
    /// A revolute or prismatic joint whose lower limit exceeds its upper limit (or is not finite).
    #[error("URDF {robot}: joint `{joint}` has limits [{lower}, {upper}]: lower must be ≤ upper and both finite")]
    BadLimits { robot: String, joint: String, lower: f64, upper: f64 },
    /// A movable joint with a zero or non-finite axis.
    #[error("URDF {robot}: joint `{joint}` has axis {axis:?}, which has no direction")]
    BadAxis { robot: String, joint: String, axis: [f64; 3] },
    /// A joint type affgrasp does not model (floating, planar, spherical).
    #[error("URDF {robot}: joint `{joint}` has type {kind}, which affgrasp does not support")]
    UnsupportedJointType { robot: String, joint: String, kind: String },
    /// Collision geometry affgrasp cannot turn into a parry shape (meshes, non-positive sizes).
    #[error("URDF {robot}: link `{link}` has unsupported collision geometry: {reason}")]
    UnsupportedGeometry { robot: String, link: String, reason: String },
    /// A joint-value vector of the wrong length.
    #[error("{model} expects {expected} joint values, got {got}")]
    DofMismatch { model: String, expected: usize, got: usize },
    /// A joint value outside its limits (or not finite).
    #[error("joint `{joint}` = {value} is outside its limits [{lower}, {upper}]")]
    JointOutOfLimits { joint: String, value: f64, lower: f64, upper: f64 },
    /// A named link or joint the caller asked for does not exist in the model.
    #[error("{model} has no {what} named `{name}`")]
    UnknownName { model: String, what: &'static str, name: String },
    /// The model is a valid URDF but not the structure this code expects (e.g. not an SDH).
    #[error("{model} does not have the expected structure: {reason}")]
    Structure { model: String, reason: String },
    /// A query input that is not finite or otherwise invalid.
    #[error("invalid {name}: {reason}")]
    InvalidInput { name: &'static str, reason: String },
    /// A mesh could not be turned into a parry collision shape.
    #[error("cannot build a collision shape from the object: {0}")]
    Geometry(#[from] affgrasp_geometry::GeometryError),
}
