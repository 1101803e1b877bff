use std::path::PathBuf;
use thiserror::Error;

/// Everything that can go wrong loading a robot description or querying a robot model.
#[derive(Debug, Error)]
pub enum RobotError {
    /// The URDF file could not be read.
    #[error("cannot read URDF {path}: {source}")]
    Io {
        /// The file that could not be read.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The text is not a URDF that urdf-rs can parse.
    #[error("cannot parse URDF {origin}: {reason}")]
    Parse {
        /// Where the text came from (a file path, or the name the caller gave).
        origin: String,
        /// urdf-rs's message.
        reason: String,
    },
    /// The description has no links at all.
    #[error("URDF {robot} has no links")]
    NoLinks {
        /// The URDF's robot name.
        robot: String,
    },
    /// Two links (or two joints) share a name.
    #[error("URDF {robot}: {what} name `{name}` is used twice")]
    DuplicateName {
        /// The URDF's robot name.
        robot: String,
        /// `"link"` or `"joint"`.
        what: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A joint names a parent or child link that the description does not define.
    #[error("URDF {robot}: joint `{joint}` refers to {role} link `{link}`, which does not exist")]
    MissingLink {
        /// The URDF's robot name.
        robot: String,
        /// The joint's name.
        joint: String,
        /// `"parent"` or `"child"`.
        role: &'static str,
        /// The link name that the joint gives and nothing defines.
        link: String,
    },
    /// A link is the child of two joints.
    #[error("URDF {robot}: link `{link}` is the child of both `{first}` and `{second}`")]
    MultipleParents {
        /// The URDF's robot name.
        robot: String,
        /// The child link's name.
        link: String,
        /// The first joint that has it as child.
        first: String,
        /// The second joint that has it as child.
        second: String,
    },
    /// The joints form a loop, so the links are not a tree.
    #[error("URDF {robot}: the joints form a cycle through link `{link}`")]
    JointCycle {
        /// The URDF's robot name.
        robot: String,
        /// A link on the cycle.
        link: String,
    },
    /// More than one link has no parent: the description is several disconnected trees.
    #[error("URDF {robot}: several root links ({roots:?}); expected exactly one")]
    MultipleRoots {
        /// The URDF's robot name.
        robot: String,
        /// The names of every link without a parent.
        roots: Vec<String>,
    },
    /// A mimic tag names a joint that does not exist, is fixed, or itself mimics another joint.
    #[error("URDF {robot}: joint `{joint}` mimics `{target}`, which {reason}")]
    BadMimicTarget {
        /// The URDF's robot name.
        robot: String,
        /// The mimicking joint's name.
        joint: String,
        /// The joint it names as its target.
        target: String,
        /// What is wrong with the target, completing "which …".
        reason: &'static str,
    },
    /// A revolute or prismatic joint whose lower limit exceeds its upper limit (or is not finite).
    #[error("URDF {robot}: joint `{joint}` has limits [{lower}, {upper}]: lower must be ≤ upper and both finite")]
    BadLimits {
        /// The URDF's robot name.
        robot: String,
        /// The joint's name.
        joint: String,
        /// The lower limit (rad for revolute, m for prismatic joints).
        lower: f64,
        /// The upper limit (rad for revolute, m for prismatic joints).
        upper: f64,
    },
    /// A movable joint with a zero or non-finite axis.
    #[error("URDF {robot}: joint `{joint}` has axis {axis:?}, which has no direction")]
    BadAxis {
        /// The URDF's robot name.
        robot: String,
        /// The joint's name.
        joint: String,
        /// The axis as given, in the joint frame.
        axis: [f64; 3],
    },
    /// A joint type affgrasp does not model (floating, planar, spherical).
    #[error("URDF {robot}: joint `{joint}` has type {kind}, which affgrasp does not support")]
    UnsupportedJointType {
        /// The URDF's robot name.
        robot: String,
        /// The joint's name.
        joint: String,
        /// The URDF joint type, lower case (`floating`, `planar`, `spherical`).
        kind: String,
    },
    /// Collision geometry affgrasp cannot turn into a parry shape (meshes, non-positive sizes).
    #[error("URDF {robot}: link `{link}` has unsupported collision geometry: {reason}")]
    UnsupportedGeometry {
        /// The URDF's robot name.
        robot: String,
        /// The link's name.
        link: String,
        /// What about the geometry is unsupported.
        reason: String,
    },
    /// A joint-value vector of the wrong length.
    #[error("{model} expects {expected} joint values, got {got}")]
    DofMismatch {
        /// The model's name.
        model: String,
        /// Its number of joint values (degrees of freedom).
        expected: usize,
        /// The length that was given.
        got: usize,
    },
    /// A joint value outside its limits (or not finite).
    #[error("joint `{joint}` = {value} is outside its limits [{lower}, {upper}]")]
    JointOutOfLimits {
        /// The joint's name.
        joint: String,
        /// The value given (rad for revolute, m for prismatic joints).
        value: f64,
        /// The joint's lower limit, same unit.
        lower: f64,
        /// The joint's upper limit, same unit.
        upper: f64,
    },
    /// A named link or joint the caller asked for does not exist in the model.
    #[error("{model} has no {what} named `{name}`")]
    UnknownName {
        /// The model's name.
        model: String,
        /// `"link"` or `"joint"`.
        what: &'static str,
        /// The name that was asked for.
        name: String,
    },
    /// The model is a valid URDF but not the structure this code expects (e.g. not an SDH).
    #[error("{model} does not have the expected structure: {reason}")]
    Structure {
        /// The model's name.
        model: String,
        /// What structure is missing or different.
        reason: String,
    },
    /// A query input that is not finite or otherwise invalid.
    #[error("invalid {name}: {reason}")]
    InvalidInput {
        /// Which input (e.g. `"target"`, `"mesh"`).
        name: &'static str,
        /// Why it is invalid.
        reason: String,
    },
    /// A mesh could not be turned into a parry collision shape.
    #[error("cannot build a collision shape from the object: {0}")]
    Geometry(#[from] affgrasp_geometry::GeometryError),
}
