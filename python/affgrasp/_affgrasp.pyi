"""Type stubs of the compiled module ``affgrasp._affgrasp`` (Rust, PyO3). Checked against the
module by ``mypy.stubtest`` in the test suite.

Conventions: lengths in metres, angles in degrees where the name says ``_deg`` and radians
elsewhere, objects in their own frame (z up, resting on the table plane at their lowest point).
Voxel grids are ``(50, 50, 50)`` uint8 arrays of 0/1 indexed ``[x, y, z]``. Every array a getter
or function returns is a new array.

Signatures follow one style: the object (mesh, cloud, path, grid) and, where there is one, the
task are positional; every option is keyword-only, in the order ``normals, seed, partial,
view_seed, log`` wherever these are shared.
"""

from os import PathLike
from typing import Any, Literal, TypedDict, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "AffgraspError",
    "BATCH_ROW_COLUMNS",
    "BatchJobError",
    "CLASSES",
    "Classification",
    "CnnModel",
    "CnnModelError",
    "DENSE_SURFACE_POINTS",
    "Dataset",
    "DatasetGenerationError",
    "Detection",
    "EvaluationError",
    "GRID",
    "GeometryInputError",
    "GraspQualityError",
    "GraspResult",
    "JOINT_NAMES",
    "ORIENTATION_BIN_COUNT",
    "ObjectClass",
    "PartCrops",
    "Pipeline",
    "PipelineError",
    "SYMMETRIC_CLASSES",
    "SettleResult",
    "SynthesisError",
    "TASKS",
    "Task",
    "VocabularyInputError",
    "VoxelGridError",
    "__version__",
    "assemble_evaluation",
    "bench_grasp",
    "bench_planner",
    "dataset_shards",
    "evaluate",
    "evaluate_part",
    "evaluation_parts",
    "extract_windows",
    "ferrari_canny",
    "load_mesh",
    "load_point_cloud",
    "partial_view",
    "sample_surface",
    "sliding_windows",
    "synth",
    "viewpoint_on_sphere",
    "voxel_of",
    "voxelize",
    "window_labels",
    "write_dataset",
    "write_dataset_index",
    "write_dataset_shard",
]

__version__: str
"""The version of the affgrasp crates the module was built from."""

# --- vocabulary ---------------------------------------------------------------------------

Task = Literal["cut", "poke", "pound", "pour", "support"]
"""A task (paper Sec. III); at runtime the same ``typing.Literal``, built from ``TASKS``."""

ObjectClass = Literal["bottle", "can", "hammer", "knife", "mug", "pan", "pen", "screwdriver", "spoon", "wine_glass"]
"""An object class (paper Sec. III); at runtime the same ``typing.Literal``, built from ``CLASSES``."""

TASKS: list[Task]
"""The five tasks in the networks' order (columns of ``Detection.scores``)."""

CLASSES: list[ObjectClass]
"""The ten classes in the CO-CNN's order (entries of ``Classification.class_probabilities``)."""

SYMMETRIC_CLASSES: list[ObjectClass]
"""The classes that are rotationally symmetric about z: their orientation bin is undefined."""

ORIENTATION_BIN_COUNT: int
"""Orientation bins about z (36, 10° each)."""

GRID: int
"""Voxels per side of every grid (50)."""

DENSE_SURFACE_POINTS: int
"""Surface samples of a full view of a mesh (30 000): what the networks were trained on and what
``Pipeline`` and ``Dataset`` sample by default."""

JOINT_NAMES: list[str]
"""The seven SDH joints in the order of ``GraspResult.joints``."""

BATCH_ROW_COLUMNS: list[tuple[str, Literal["string", "int64", "double", "bool"], bool]]
"""The columns of a batch row (``rows.parquet``, ``Pipeline.batch_row``) in order: name, Arrow
type and whether it may be null (docs/scale.md describes each)."""

# --- errors -------------------------------------------------------------------------------

class AffgraspError(ValueError):
    """Base class of every affgrasp error (a ``ValueError``). Besides its subclasses, only
    ``FileNotFoundError`` / ``OSError`` (files) and ``TypeError`` / ``OverflowError`` (arguments
    of the wrong Python type or range) come out of the module."""

class GeometryInputError(AffgraspError):
    """A mesh or point cloud that cannot be used: wrong shape or dtype, NaN or infinite values,
    an empty or degenerate cloud, too few points for normals, a bad face index, a malformed file,
    a partial view of a cloud."""

class VoxelGridError(AffgraspError):
    """A voxel grid, window or crop that cannot be built (wrong shape, cells other than 0/1)."""

class VocabularyInputError(AffgraspError):
    """An unknown class, task, label or orientation bin, e.g. the task ``"stab"``."""

class SynthesisError(AffgraspError):
    """A procedural object that could not be generated."""

class DatasetGenerationError(AffgraspError):
    """A dataset request that cannot be served (an unknown split, a batch size of 0, ...)."""

class GraspQualityError(AffgraspError):
    """Contacts or parameters for which grasp quality is undefined."""

class CnnModelError(AffgraspError):
    """A model file, card or input grid that the CNN engine cannot use (a missing file is a
    ``FileNotFoundError``)."""

class PipelineError(AffgraspError):
    """A pipeline that cannot be loaded or configured (weights, thresholds), or a stage that
    failed on usable input."""

class EvaluationError(AffgraspError):
    """An evaluation or benchmark that cannot run: bad settings, a malformed mesh manifest, a
    plot that cannot be drawn."""

class BatchJobError(AffgraspError):
    """A batch that cannot run: an input that names no object (a missing path, a glob that
    matches nothing), a task or seed list that cannot be read, an unwritable Parquet file."""

# --- geometry -----------------------------------------------------------------------------

_F64 = npt.NDArray[np.float64]
_F32 = npt.NDArray[np.float32]
_I64 = npt.NDArray[np.int64]
_U8 = npt.NDArray[np.uint8]
_Bool = npt.NDArray[np.bool_]
_Path = str | PathLike[str]
_Vec3 = tuple[float, float, float] | list[float]

def load_mesh(path: _Path) -> tuple[_F64, _I64]:
    """Loads an OBJ, STL or PLY mesh: ``(vertices (V, 3) float64, faces (F, 3) int64)``.
    Raises ``FileNotFoundError`` / ``OSError`` for a file that cannot be read and
    ``GeometryInputError`` for one that does not parse."""

def load_point_cloud(path: _Path) -> tuple[_F64, _F64 | None]:
    """Loads a point cloud (PLY, XYZ, NPY, or a mesh file's vertices): ``(points (N, 3)
    float64, normals (N, 3) float64 or None)``."""

def sample_surface(vertices: _F64, faces: _I64, count: int, *, seed: int = 0) -> tuple[_F64, _F64, _I64]:
    """``count`` area-weighted samples of the mesh's surface, seeded: ``(points (count, 3)
    float64, outward unit normals (count, 3) float64, face index (count,) int64)``."""

def partial_view(
    vertices: _F64,
    faces: _I64,
    viewpoint: _Vec3,
    *,
    resolution: int = 160,
    distance_radii: float = 3.0,
    depth_noise_std: float = 0.0,
    noise_seed: int = 0,
) -> tuple[_F64, _F64, _I64, list[float]]:
    """What a virtual depth camera sees of the mesh: ``(points (N, 3) float64, outward normals
    (N, 3) float64, face index (N,) int64, camera position [x, y, z])``. ``viewpoint`` is the
    direction from the object's centre to the camera (any length), ``resolution`` the rays per
    image side, ``distance_radii`` the camera's distance in bounding-sphere radii,
    ``depth_noise_std`` Gaussian depth noise in metres (seeded by ``noise_seed``)."""

def viewpoint_on_sphere(seed: int) -> list[float]:
    """A unit direction ``[x, y, z]`` drawn uniformly on the sphere from ``seed`` (the viewpoint
    of ``Pipeline``'s partial view with ``view_seed=seed``)."""

# --- voxels -------------------------------------------------------------------------------

def voxelize(points: _F64) -> tuple[_U8, list[float], float]:
    """VOXELIZE (Algorithm 1, line 1): ``(grid (50, 50, 50) uint8, origin [x, y, z] in metres,
    voxel_size in metres)``. ``points`` is (N, 3) float64."""

def voxel_of(points: _F64, origin: _Vec3, voxel_size: float) -> _I64:
    """GET-VOXEL for many points: an (N, 3) int64 array of voxel indices, rows of -1 for points
    outside the grid given by ``origin`` and ``voxel_size`` (metres)."""

def sliding_windows() -> tuple[_I64, _I64]:
    """The 240 sliding windows (λ ∈ {15..40}) as ``(sizes (W,) int64, starts (W, 3) int64)``, in
    the engine's order."""

def extract_windows(grid: _U8) -> tuple[_U8, _Bool]:
    """Every window of ``grid`` rescaled to 50³: ``(windows (W, 50, 50, 50) uint8, empty (W,)
    bool)``."""

def window_labels(grid: _U8, labels: _U8) -> _I64:
    """The majority affordance id of each window's occupied voxels (the AFF-CNN's window
    target), -1 for an empty window: (W,) int64 in ``sliding_windows`` order. ``labels`` holds
    one affordance id per voxel of ``grid`` (both (50, 50, 50) uint8)."""

# --- generated objects and data sets ------------------------------------------------------

_Split = Literal["train", "test"]
_View = Literal["full", "partial", "table", "scan"]

def synth(class_name: ObjectClass, seed: int) -> tuple[_F64, _I64, _U8, _I64, list[str]]:
    """Instance ``seed`` of ``class_name`` in its nominal frame: ``(vertices (V, 3) float64,
    faces (F, 3) int64, face_labels (F,) uint8 affordance ids, face_parts (F,) int64,
    part_names)``; ``synth(...)[:2]`` is a mesh for ``Pipeline``."""

@final
class Dataset:
    """Whole-object samples of the 70/30 split, generated on demand in parallel. Iterating gives
    dicts of ``grids`` (B, 50, 50, 50) uint8, ``labels`` (B, 50, 50, 50) uint8 per-voxel
    affordance ids, and ``classes``, ``orientations``, ``instances`` (B,) int64."""

    def __new__(
        cls,
        split: _Split,
        objects_per_class: int,
        *,
        view: _View = "full",
        epoch: int = 0,
        batch_size: int = 50,
        shuffle: bool = True,
        surface_points: int = ...,
    ) -> Dataset:
        """The samples of ``split`` among ``objects_per_class`` instances per class, in batches
        of ``batch_size``, shuffled per ``epoch``, seen as ``view``: ``"full"`` (``surface_points``
        samples, default ``DENSE_SURFACE_POINTS``), ``"partial"`` (a depth camera on the sphere,
        the paper's), ``"table"`` (a structured-light camera looking down at the object on a
        table, with the sensor's noise) or ``"scan"`` (the whole surface sparser, unevenly dense,
        with holes and up to 2 mm of noise)."""
    def __len__(self) -> int:
        """Samples in one pass."""
    def __iter__(self) -> Dataset: ...
    def __next__(self) -> dict[str, npt.NDArray[np.generic]]: ...

@final
class PartCrops:
    """AFF-CNN part crops: iterating gives dicts of ``grids`` (B, 50, 50, 50) uint8, ``tasks``
    (B,) int64 (index into ``TASKS``) and ``classes`` (B,) int64. A batch holds the crops of
    ``batch_objects`` objects: for every part that affords a task, one plain crop and
    ``augmented`` augmented ones."""

    def __new__(
        cls,
        split: _Split,
        objects_per_class: int,
        *,
        view: _View = "full",
        epoch: int = 0,
        batch_objects: int = 16,
        augmented: int = 2,
        shuffle: bool = True,
        surface_points: int = ...,
    ) -> PartCrops:
        """The crops of ``split``'s objects (arguments as for ``Dataset``)."""
    def __len__(self) -> int:
        """Objects in one pass."""
    def __iter__(self) -> PartCrops: ...
    def __next__(self) -> dict[str, npt.NDArray[np.generic]]: ...

def write_dataset(
    out: _Path,
    objects_per_class: int,
    *,
    shard_size: int = 500,
    augmented_crops: int = 2,
    surface_points: int = ...,
) -> dict[str, Any]:
    """``affgrasp dataset``: the train and test splits (70/30), full and partial views, and
    ``augmented_crops`` augmented part crops per part besides the plain one, as NumPy shards in
    ``out`` (docs/training.md describes the files); shards an interrupted run finished are kept.
    Returns ``index.json`` as a dict, with ``kept_shards``."""

def dataset_shards(out: _Path, objects_per_class: int, *, shard_size: int = 500) -> list[str]:
    """The first of ``write_dataset``'s three steps, for running the shards elsewhere
    (``affgrasp.ray.generate_dataset``): readies ``out`` (creates it, removes a killed run's
    temporary files and the old index) and returns the shards' prefixes in index order."""

def write_dataset_shard(
    out: _Path,
    prefix: str,
    objects_per_class: int,
    *,
    shard_size: int = 500,
    augmented_crops: int = 2,
    surface_points: int = ...,
) -> dict[str, Any]:
    """Makes shard ``prefix`` in ``out`` (or keeps it when a run with the same options finished
    it): ``{"entry": {...}, "kept": bool}``. The files are those ``write_dataset`` makes."""

def write_dataset_index(
    out: _Path,
    entries: list[dict[str, Any]],
    objects_per_class: int,
    *,
    shard_size: int = 500,
    augmented_crops: int = 2,
    surface_points: int = ...,
    kept_shards: int = 0,
) -> dict[str, Any]:
    """Writes ``out/index.json`` from every shard's entry, in the order ``dataset_shards`` gave
    (anything else is a ``DatasetGenerationError``), as the last file of the dataset. Returns it
    as a dict, with ``kept_shards``."""

# --- grasp quality ------------------------------------------------------------------------

def ferrari_canny(
    points: _F64,
    normals: _F64,
    *,
    mu: float = 0.5,
    edges: int = 8,
    torque_scale: float | None = None,
    center: _Vec3 | None = None,
) -> float:
    """Ferrari–Canny ε of point contacts with Coulomb friction ``mu`` (L1 wrench space, the
    friction cone linearised into ``edges`` edges). ``points`` and ``normals`` are (k, 3)
    float64; the normals point out of the surface (the contact force pushes along their
    negation). ``center`` defaults to the points' mean, ``torque_scale`` to 1. ε > 0 is force
    closure."""

# --- CNN engine ---------------------------------------------------------------------------

@final
class CnnModel:
    """A network (AFF-CNN or CO-CNN) loaded from a model card or an ONNX file."""

    @staticmethod
    def load(path: _Path) -> CnnModel:
        """Loads a model card (``.json``) with the safetensors or ONNX weights it names, or a
        bare ``.onnx``. A missing file is a ``FileNotFoundError``, anything else unusable a
        ``CnnModelError``."""
    @property
    def grid_size(self) -> int:
        """Voxels per side of the input grid."""
    @property
    def heads(self) -> list[tuple[str, list[str]]]:
        """``(head name, label names)`` per output head, in output order."""
    def forward(self, grids: _U8) -> dict[str, _F32]:
        """Runs ``grids`` ((N, n, n, n) uint8 of 0/1, indexed [x, y, z], n = ``grid_size``;
        read in place when C-contiguous) through the network: ``{head name: (N, labels)
        float32 probabilities}``. Releases the GIL; parallel over the grids."""

# --- the pipeline -------------------------------------------------------------------------

_Object = _F64 | tuple[_F64, _I64] | _Path

@final
class Detection:
    """Affordance scores of every observed point (Algorithm 1, lines 1–11), for one task."""

    @property
    def task(self) -> Task:
        """The task ``afforded`` is about."""
    @property
    def threshold(self) -> float:
        """ε: a point affords the task when its score exceeds it."""
    @property
    def points(self) -> _F64:
        """(N, 3) float64 observed points: the given cloud, or a mesh's surface samples or
        partial view."""
    @property
    def scores(self) -> _F32:
        """(N, 5) float32 scores in [0, 1] of each point's voxel, columns in ``TASKS`` order."""
    @property
    def afforded(self) -> _Bool:
        """(N,) bool A_t: ``scores[:, TASKS.index(task)] > threshold``."""
    def __len__(self) -> int:
        """N, the number of observed points."""

@final
class Classification:
    """The object's class and z-orientation as the CO-CNN sees them (Algorithm 1, lines 12–13:
    the mean over the grid and its three quarter turns about z)."""

    @property
    def class_name(self) -> ObjectClass:
        """The most probable class."""
    @property
    def class_probabilities(self) -> _F32:
        """(10,) float32 class probabilities in ``CLASSES`` order, calibrated (the weights'
        ``class_calibration.json``)."""
    @property
    def orientation_bin(self) -> int:
        """The most probable orientation bin, 0..36; bin k covers k·10°."""
    @property
    def orientation_deg(self) -> float:
        """The bin's angle about z in degrees, from the class's nominal frame."""
    @property
    def orientation_probabilities(self) -> _F32:
        """(36,) float32 orientation-bin probabilities."""
    @property
    def runner_up(self) -> tuple[ObjectClass, float]:
        """The second most probable class and its probability."""
    @property
    def orientation_candidates(self) -> list[tuple[int, float]]:
        """The orientation with its 180° ambiguity explicit: ``[(bin, p), (bin, p)]``, the bin read
        and the best bin of the opposite half circle, each with its half's probability; ``[]``
        for a rotationally symmetric class."""

class _Phase(TypedDict):
    name: str
    drift_m: float
    rotation_deg: float
    max_drift_m: float
    max_rotation_deg: float
    held: bool

@final
class SettleResult:
    """The rapier settling check of a planned grasp (the grasp report's ``settle`` section, and
    the fingers' forces)."""

    @property
    def success(self) -> bool:
        """The whole protocol held: the lift, and every phase before and after it."""
    @property
    def lifted(self) -> bool | None:
        """The lift off the table held: the object rose ≥ 8 cm and stayed within 2 cm / 15° of
        its place in the hand; None for a check without the table."""
    @property
    def raised_m(self) -> float | None:
        """How far the object's centre of mass rose in the lift (m); None without the table."""
    @property
    def drift_m(self) -> float:
        """The largest drift of the object's centre of mass in the palm frame after closing (m)."""
    @property
    def rotation_deg(self) -> float:
        """The largest rotation of the object relative to the palm after closing (degrees)."""
    @property
    def fingers_in_contact(self) -> int:
        """Fingers pushing on the object at the end of closing (0..3)."""
    @property
    def finger_forces_n(self) -> _F64:
        """(3,) float64 contact force of each finger at the end of closing (N)."""
    @property
    def object_mass_kg(self) -> float:
        """The simulated object's mass (kg)."""
    @property
    def phases(self) -> list[_Phase]:
        """One dict per phase (``table settle``, ``approach``, ``close``, ``lift``,
        ``gravity ±x/±y/±z``, ``shake``)."""

@final
class GraspResult:
    """One ``Pipeline.plan`` / ``Pipeline.grasp`` query. Its scalars are read from the grasp
    report (``report()``, the document of ``affgrasp grasp --json``); the properties marked
    "None without a grasp" are None when ``found`` is False."""

    @property
    def found(self) -> bool:
        """Whether the planner found a grasp."""
    @property
    def reason(self) -> str:
        """``"found"``, or why no grasp came out."""
    @property
    def task(self) -> Task:
        """The task asked."""
    @property
    def class_name(self) -> ObjectClass:
        """The CO-CNN's class."""
    @property
    def orientation_bin(self) -> int:
        """The CO-CNN's z-orientation bin (0..36, 10° each)."""
    @property
    def classification(self) -> Classification:
        """The whole classification, probabilities included."""
    @property
    def detection(self) -> Detection:
        """The per-point affordance scores of the observed cloud for ``task`` (threshold:
        ``affordance_threshold``)."""
    @property
    def affordance_threshold(self) -> float:
        """The ε of A_t: the task's, moved for ψ = −1 (not the grasp quality ``epsilon``)."""
    @property
    def epsilon(self) -> float | None:
        """The grasp's Ferrari–Canny ε (> 0: force closure); None without a grasp."""
    @property
    def contacts(self) -> _F64 | None:
        """(3, 3) float64 fingertip contact points (finger 1, finger 2, thumb); None without a grasp."""
    @property
    def contact_normals(self) -> _F64 | None:
        """(3, 3) float64 outward unit surface normals at the contacts; None without a grasp."""
    @property
    def contact_indices(self) -> _I64 | None:
        """(3,) int64 rows of ``planner_points`` the contacts are; None without a grasp."""
    @property
    def joints(self) -> _F64 | None:
        """(7,) float64 SDH joint angles in radians, in ``JOINT_NAMES`` order; None without a grasp."""
    @property
    def palm_pose(self) -> _F64 | None:
        """(4, 4) float64 homogeneous palm pose in the object frame; None without a grasp."""
    @property
    def approach(self) -> _F64 | None:
        """(3,) float64 unit approach direction e (the palm normal); None without a grasp."""
    @property
    def approach_error_deg(self) -> float | None:
        """∠(a, e) in degrees between D's axis and the grasp's approach; None without a grasp."""
    @property
    def preferred_approach(self) -> _F64 | None:
        """(3,) float64 unit axis a of the approach cone D; None when the class does not afford
        the task."""
    @property
    def approach_tolerance_deg(self) -> float | None:
        """θ, D's half-angle in degrees; None when the class does not afford the task."""
    @property
    def contacts_in_allowed_region(self) -> bool | None:
        """Whether every contact lies in O_t; None without a grasp."""
    @property
    def arm_reachable(self) -> bool | None:
        """Whether the KR5 reaches the grasp along a planned collision-free motion; None
        without a grasp."""
    @property
    def arm_joints(self) -> _F64 | None:
        """(6,) float64 KR5 joints A1…A6 at the grasp in radians; None without a reached grasp."""
    @property
    def ik_branch(self) -> str | None:
        """The closed-form IK branch at the grasp, e.g. ``"front/elbow-up/wrist-positive"``;
        None without a reached grasp."""
    @property
    def arm_reason(self) -> str | None:
        """Why the arm does not reach the grasp found, or, when it reaches none of the grasps
        found, the deepest contact at the one it came nearest; None otherwise."""
    @property
    def arm_path(self) -> _F64:
        """(N, 7) float64 the arm's timed path home → pre-grasp → grasp → lifted: each row
        ``t`` (s) then A1…A6 (rad); (0, 7) without a motion."""
    @property
    def arm_path_phases(self) -> list[str]:
        """The part of the motion each row of ``arm_path`` ends: ``"transit"``,
        ``"approach"`` or ``"lift"``."""
    @property
    def arm_duration_s(self) -> float | None:
        """Duration of the timed path (s); None without a motion."""
    @property
    def arm_path_length_rad(self) -> float | None:
        """Joint-space length of the path (rad); None without a motion."""
    @property
    def arm_planning_s(self) -> float | None:
        """Seconds spent planning the motion (wall clock); None without a motion."""
    @property
    def mass_kg(self) -> float | None:
        """The object's mass (kg) the grasp was checked against and the physics check simulates;
        None when the class does not afford the task."""
    @property
    def center_of_mass(self) -> tuple[float, float, float] | None:
        """The object's centre of mass (metres, object frame); None as for ``mass_kg``."""
    @property
    def drive_load(self) -> float | None:
        """The largest fraction of the SDH's finger torque limits that holding the object's
        weight takes while the arm lifts and carries it (≤ 1: the planner's hold check); None
        without a grasp."""
    @property
    def object_pose(self) -> tuple[float, float, float]:
        """Where the object rests on the table: (x m, y m, yaw degrees) in the robot's base frame."""
    @property
    def approach_tilt_deg(self) -> float:
        """How far D was tilted down from the nominal approach because the arm could not
        execute it with the object on the table (degrees; 0: not tilted, else θ or 2θ)."""
    @property
    def ik_residual_m(self) -> float | None:
        """The fingertip IK residual R in metres; None without a grasp."""
    @property
    def planner_points(self) -> _F64:
        """(M, 3) float64 the planner's contact candidates: an even subsample (M ≤ 1024) of the
        observed cloud."""
    @property
    def planner_indices(self) -> _I64:
        """(M,) int64 rows of ``detection.points`` that ``planner_points`` are."""
    @property
    def affords(self) -> _Bool:
        """(M,) bool A_t per planner point."""
    @property
    def allowed(self) -> _Bool:
        """(M,) bool O_t per planner point: where the fingertips may go; empty (0,) when the
        class does not afford the task."""
    @property
    def collision_source(self) -> Literal["mesh", "voxel_shell"]:
        """What the planner kept the hand out of: the mesh (a full view of a mesh) or the voxel
        shell of the observed points (a partial view or a cloud)."""
    @property
    def timings(self) -> dict[str, float]:
        """Seconds per stage: ``observe``, ``voxelize``, ``detect``, ``classify``,
        ``constraints``, ``plan`` (the arm's motion planning included), ``motion`` (that part of
        ``plan``), ``settle`` (0 without physics), ``log`` (0 without a log) and ``total``: the
        report's ``timings_s`` less ``load``."""
    @property
    def settle(self) -> SettleResult | None:
        """The physics check (``Pipeline.grasp`` with a grasp found), else None."""
    def to_json(self) -> str:
        """The grasp report as one line of JSON, keys sorted: the document ``affgrasp grasp
        --json`` prints (docs/grasp-json.md)."""
    def report(self) -> dict[str, Any]:
        """The grasp report as a dict (``json.loads(self.to_json())``)."""

@final
class Pipeline:
    """The loaded AFF-CNN and CO-CNN, the SDH/KR5 robot and the pipeline's parameters. Load once,
    query many times; each query is deterministic in its seeds. Every query releases the GIL."""

    def __new__(cls, weights: _Path | None = None, *, affordance_thresholds: float | dict[Task, float] | None = None) -> Pipeline:
        """The bundled weights (compiled into the module), or those of the folder ``weights``
        (``aff_cnn.json``, ``co_cnn.json``, ``affordance_threshold.json``).
        ``affordance_thresholds`` replaces the ε per task that ships with the weights: one float
        in [0, 1) for every task, or a dict from each of the five tasks to its ε."""
    @property
    def affordance_thresholds(self) -> dict[Task, float]:
        """ε per task: a point affords a task when its score exceeds the task's ε."""
    @property
    def class_temperature(self) -> float:
        """T of the class calibration (the weights' ``class_calibration.json``): the class
        log-probabilities are divided by it."""
    @property
    def uncertain_class_below(self) -> float:
        """Below this calibrated class probability a grasp result says the class is uncertain."""
    def detect(
        self,
        mesh_or_points: _Object,
        task: Task,
        *,
        normals: _F64 | None = None,
        seed: int = 0,
        partial: bool = False,
        view_seed: int = 0,
    ) -> Detection:
        """Affordance scores of every observed point for ``task``. ``mesh_or_points``: an (N, 3)
        float64 cloud (with optional ``normals`` (N, 3)), a ``(vertices, faces)`` mesh or a
        path to a mesh or cloud file. A mesh is observed by ``DENSE_SURFACE_POINTS`` surface
        samples drawn with ``seed``, or with ``partial=True`` by a virtual depth camera at
        ``viewpoint_on_sphere(view_seed)``."""
    def classify(
        self,
        mesh_or_points: _Object,
        *,
        normals: _F64 | None = None,
        seed: int = 0,
        partial: bool = False,
        view_seed: int = 0,
    ) -> Classification:
        """The CO-CNN's class and z-orientation of the object (the object and the options as
        for ``detect``)."""
    def plan(
        self,
        mesh_or_points: _Object,
        task: Task,
        *,
        normals: _F64 | None = None,
        seed: int = 0,
        partial: bool = False,
        view_seed: int = 0,
        log: _Path | None = None,
        object_pose: tuple[float, float, float] | None = None,
        mass: float | None = None,
        density: float | None = None,
    ) -> GraspResult:
        """Algorithm 1 without physics: detection, classification, O_t and D, and the fingertip
        planner seeded by ``seed`` (also the surface sampling's seed). A class that does not
        afford the task, or no grasp found, is a result with ``found == False`` and a
        ``reason``, not an error. The grasp counts as found only when the KR5 reaches it along
        a collision-free motion (``arm_path``). ``log`` writes the run as an MCAP file, creating
        its folder when it is missing. ``object_pose=(x, y, yaw_deg)`` places the object on the
        workcell's table (metres in the robot's base frame; default the workcell's spot,
        (0.55, 0, 0)); off the table, inside the robot's base or not finite is a
        ``PipelineError``. ``mass`` (kg) or ``density`` (kg/m³, default 1000 over the convex
        decomposition's volume) sets the weight the grasp must hold with the SDH's finger
        torques (``drive_load``) and the physics check simulates; both at once is a
        ``ValueError``. The object and the other options as for ``detect``."""
    def grasp(
        self,
        mesh_or_points: _Object,
        task: Task,
        *,
        normals: _F64 | None = None,
        seed: int = 0,
        partial: bool = False,
        view_seed: int = 0,
        log: _Path | None = None,
        object_pose: tuple[float, float, float] | None = None,
        mass: float | None = None,
        density: float | None = None,
    ) -> GraspResult:
        """``plan`` with the rapier check in the loop (``GraspResult.settle``): the object rests
        on the table, the hand comes in from the pre-grasp, closes, lifts it 10 cm and holds it
        under six gravity directions and a shake. The candidates the arm reaches are simulated in
        the planner's order until one holds (at most 3); when none holds there is no grasp, and
        ``report()["physics_trials"]`` says how each failed. The same arguments."""

    def grasp_scene(
        self,
        scene: _F64,
        task: Task,
        *,
        camera_pose: tuple[tuple[float, float, float], tuple[float, float, float, float]] | None = None,
        intrinsics: tuple[float, float, float, float] | None = None,
        pick: Literal["nearest", "largest"] | tuple[float, float, float] | None = None,
        seed: int = 0,
        log: _Path | None = None,
    ) -> GraspResult:
        """``grasp`` on a table-top scene (``affgrasp grasp --scene`` / ``--intrinsics``): the
        table is found (RANSAC, seeded by ``seed``), the object ``pick`` names is cut out of it
        (``"nearest"`` the robot, the default; ``"largest"``; or the one nearest an (x, y, z)
        world point), cleaned, its hidden side completed when its class is rotationally
        symmetric, and grasped where it stands on the table found. ``scene`` is an (N, 3) cloud in
        the world (robot base) frame, or with ``intrinsics=(fx, fy, cx, cy)`` an (H, W) depth image
        in metres (0 or NaN: no return). ``camera_pose=((x, y, z), (qx, qy, qz, qw))`` is the
        camera's optical frame (x right, y down, z forward) in the world; a depth image needs it,
        a cloud uses it to turn the normals. ``report()["scene"]`` and ``["cleaning"]`` say what
        was found and done (docs/sensor.md)."""

    def batch(
        self,
        inputs: _Path | list[_Path],
        out: _Path,
        *,
        tasks: str | list[str] | None = None,
        seeds: str | int | list[int] | None = None,
        threads: int | None = None,
        object_pose: tuple[float, float, float] | None = None,
        logs: bool = False,
    ) -> dict[str, Any]:
        """``affgrasp batch`` on this pipeline: every (object, task, seed) of ``inputs`` (folders
        — with a ``manifest.json``, the meshes it lists and their true classes — manifests, globs
        or files) × ``tasks`` (``"afforded"``, the default: those the true class affords, or the
        class the CO-CNN reads; ``"all"``; ``"cut,poke"`` or a list) × ``seeds`` (``"0-3"``, an
        int or a list; default 0), on ``threads`` workers (default one per core). Rows go to
        ``out/rows.jsonl`` as they finish and, sorted, to ``out/rows.parquet``; a rerun into
        ``out`` computes only the rows that are missing. ``object_pose=(x, y, yaw_deg)`` for every
        object; ``logs`` writes an MCAP log per row to ``out/logs``. A file the pipeline cannot
        use gives rows with its error, not an exception. Returns ``out/summary.json`` as a dict;
        Ctrl-C stops it and keeps the rows finished."""

    def batch_jobs(
        self,
        inputs: _Path | list[_Path],
        *,
        tasks: str | list[str] | None = None,
        seeds: str | int | list[int] | None = None,
    ) -> list[dict[str, Any]]:
        """The rows ``batch`` computes for these arguments, in order, each as ``{"input", "task",
        "seed", "true_class"}`` for ``batch_row``; with ``"afforded"`` tasks an object without a
        manifest class is classified here."""

    def batch_row(
        self,
        input: _Path,
        task: Task,
        *,
        seed: int = 0,
        true_class: str | None = None,
        object_pose: tuple[float, float, float] | None = None,
    ) -> dict[str, Any]:
        """One row of a batch (the columns of ``BATCH_ROW_COLUMNS``): the grasp of the object in
        ``input`` for ``task`` with ``seed``, resting at ``object_pose``; equal to the row
        ``batch`` writes for the same key, timings and digest aside."""

# --- evaluation and benchmarks --------------------------------------------------------------

def evaluate(
    weights: _Path,
    *,
    objects_per_class: int = 1000,
    affordance_objects_per_class: int = 100,
    meshes: _Path | None = None,
    out: _Path | None = None,
) -> dict[str, Any]:
    """The paper's evaluation (``affgrasp eval``) with the networks of the folder ``weights``
    (aff_cnn.json, co_cnn_full.json, co_cnn_partial.json, co_cnn.json): thresholds chosen on
    training objects, affordance F1 and ROC, class and orientation accuracy on the held-out test
    split, and the real meshes of ``meshes`` (default ``../shared/meshes``; skipped without a manifest.json). ``out`` writes
    report.json, report.md, the plots, affordance_threshold.json and class_calibration.json there. Returns report.json as
    a dict (its ``summary`` is ``affgrasp eval --json``). Releases the GIL; minutes at the default
    sizes."""

def evaluation_parts(
    *, objects_per_class: int = 1000, affordance_objects_per_class: int = 100, part_size: int = 50
) -> list[dict[str, Any]]:
    """``evaluate``'s per-object work as parts of at most ``part_size`` objects, each
    ``{"phase", "first", "end"}`` (phases: ``thresholds``, ``affordance_full``,
    ``affordance_partial``, ``class_full_on_full``, ``class_full_on_partial``,
    ``class_partial_on_partial``, ``calibration``, ``shipped_on_full``, ``shipped_on_partial``),
    for running elsewhere (``affgrasp.ray.evaluate``)."""

def evaluate_part(
    weights: _Path, part: dict[str, Any], *, objects_per_class: int = 1000, affordance_objects_per_class: int = 100
) -> dict[str, Any]:
    """Measures one part of ``evaluation_parts`` with the networks of ``weights``:
    ``{"part": ..., "result": ...}`` (voxel and window counts, or class predictions) for
    ``assemble_evaluation``. A part outside its phase's objects is an ``EvaluationError``."""

def assemble_evaluation(
    weights: _Path,
    results: list[dict[str, Any]],
    *,
    objects_per_class: int = 1000,
    affordance_objects_per_class: int = 100,
    meshes: _Path | None = None,
    out: _Path | None = None,
) -> dict[str, Any]:
    """``evaluate``'s report from every part's result, in any order (the real meshes of ``meshes``
    are evaluated here; ``out`` writes the files): the same report ``evaluate`` returns. Parts
    that miss or repeat objects are an ``EvaluationError`` naming the phase."""

def bench_planner(*, instances: int = 2, rotations: int = 2, seed: int = 0, ablations: bool = True) -> dict[str, Any]:
    """The planner alone on generated scenes of every (class, task) pair with their true
    constraints, and with ``ablations`` the paper's Fig. 19 ablations (``affgrasp
    bench-planner --json``): the report with every run. Deterministic in ``seed``."""

def bench_grasp(
    *,
    weights: _Path | None = None,
    meshes: _Path | None = None,
    seeds: int = 4,
    instances: int = 5,
    seed: int = 0,
    arm_ablation: bool = True,
    out: _Path | None = None,
) -> dict[str, Any]:
    """The whole pipeline, the arm's motion and the physics check with the table included
    (``affgrasp bench-grasp``), on the real meshes of ``meshes`` (default ``../shared/meshes``;
    every afforded task, seeds ``0..seeds``, a random turn about z each) and on ``instances``
    held-out generated objects per class, with and without the task constraints; with
    ``arm_ablation`` every run again with the arm checked only at the end. Bundled weights unless
    ``weights``. ``out`` writes report.json and report.md there. Returns report.json as a dict."""
