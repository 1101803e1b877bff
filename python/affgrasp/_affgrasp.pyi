"""Type stubs of the compiled module ``affgrasp._affgrasp``. Checked against the module by
``mypy.stubtest`` in the test suite."""

import numpy as np
from typing import Any, final
import numpy.typing as npt
from os import PathLike

__all__ = [
    "AffgraspError",
    "CLASSES",
    "Classification",
    "CnnModel",
    "CnnModelError",
    "Dataset",
    "DatasetGenerationError",
    "Detection",
    "GRID",
    "GeometryInputError",
    "GraspQualityError",
    "GraspResult",
    "JOINT_NAMES",
    "PartCrops",
    "Pipeline",
    "PipelineError",
    "SettleResult",
    "SynthesisError",
    "TASKS",
    "VocabularyInputError",
    "VoxelGridError",
    "__version__",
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
]

__version__: str
GRID: int

class AffgraspError(ValueError): ...
class GeometryInputError(AffgraspError): ...
class VoxelGridError(AffgraspError): ...
class VocabularyInputError(AffgraspError): ...

_F64 = npt.NDArray[np.float64]
_I64 = npt.NDArray[np.int64]
_U8 = npt.NDArray[np.uint8]

def load_mesh(path: str | PathLike[str]) -> tuple[_F64, _I64]: ...
def load_point_cloud(path: str | PathLike[str]) -> tuple[_F64, _F64 | None]: ...
def sample_surface(vertices: _F64, faces: _I64, count: int, seed: int = 0) -> tuple[_F64, _F64, _I64]: ...
def partial_view(
    vertices: _F64,
    faces: _I64,
    viewpoint: tuple[float, float, float] | list[float],
    resolution: int = 160,
    distance_radii: float = 3.0,
    depth_noise_std: float = 0.0,
    noise_seed: int = 0,
) -> tuple[_F64, _F64, _I64, list[float]]: ...
def viewpoint_on_sphere(seed: int) -> list[float]: ...
def voxelize(points: _F64) -> tuple[_U8, list[float], float]: ...
def voxel_of(points: _F64, origin: tuple[float, float, float] | list[float], voxel_size: float) -> _I64: ...
def sliding_windows() -> tuple[_I64, _I64]: ...
def extract_windows(grid: _U8) -> tuple[_U8, npt.NDArray[np.bool_]]: ...
def window_labels(grid: _U8, labels: _U8) -> _I64: ...

class SynthesisError(AffgraspError): ...
class DatasetGenerationError(AffgraspError): ...

CLASSES: list[str]
TASKS: list[str]

def synth(class_name: str, seed: int) -> tuple[_F64, _I64, _U8, _I64, list[str]]: ...

@final
class Dataset:
    def __new__(
        cls,
        split: str,
        objects_per_class: int,
        partial: bool = False,
        epoch: int = 0,
        batch_size: int = 50,
        shuffle: bool = True,
        surface_points: int = 30000,
    ) -> Dataset: ...
    def __len__(self) -> int: ...
    def __iter__(self) -> Dataset: ...
    def __next__(self) -> dict[str, npt.NDArray[np.generic]]: ...

@final
class PartCrops:
    def __new__(
        cls,
        split: str,
        objects_per_class: int,
        partial: bool = False,
        epoch: int = 0,
        batch_objects: int = 16,
        augmented: int = 2,
        shuffle: bool = True,
        surface_points: int = 30000,
    ) -> PartCrops: ...
    def __len__(self) -> int: ...
    def __iter__(self) -> PartCrops: ...
    def __next__(self) -> dict[str, npt.NDArray[np.generic]]: ...

class GraspQualityError(AffgraspError): ...

def ferrari_canny(
    points: _F64,
    normals: _F64,
    mu: float = 0.5,
    edges: int = 8,
    torque_scale: float | None = None,
    center: tuple[float, float, float] | list[float] | None = None,
) -> float: ...

class CnnModelError(AffgraspError): ...

@final
class CnnModel:
    @staticmethod
    def load(path: str | PathLike[str]) -> CnnModel: ...
    @property
    def grid_size(self) -> int: ...
    @property
    def heads(self) -> list[tuple[str, list[str]]]: ...
    def forward(self, grids: _U8) -> dict[str, npt.NDArray[np.float32]]: ...

class PipelineError(AffgraspError): ...

JOINT_NAMES: list[str]

_Object = _F64 | tuple[_F64, _I64] | str | PathLike[str]

@final
class Detection:
    @property
    def task(self) -> str: ...
    @property
    def threshold(self) -> float: ...
    @property
    def points(self) -> _F64: ...
    @property
    def scores(self) -> npt.NDArray[np.float32]: ...
    @property
    def afforded(self) -> npt.NDArray[np.bool_]: ...
    def __len__(self) -> int: ...

@final
class Classification:
    @property
    def class_name(self) -> str: ...
    @property
    def class_probabilities(self) -> npt.NDArray[np.float32]: ...
    @property
    def orientation_bin(self) -> int: ...
    @property
    def orientation_deg(self) -> float: ...
    @property
    def orientation_probabilities(self) -> npt.NDArray[np.float32]: ...

@final
class SettleResult:
    @property
    def success(self) -> bool: ...
    @property
    def drift_m(self) -> float: ...
    @property
    def rotation_deg(self) -> float: ...
    @property
    def fingers_in_contact(self) -> int: ...
    @property
    def finger_forces_n(self) -> _F64: ...
    @property
    def object_mass_kg(self) -> float: ...
    @property
    def phases(self) -> list[dict[str, Any]]: ...

@final
class GraspResult:
    @property
    def found(self) -> bool: ...
    @property
    def reason(self) -> str: ...
    @property
    def task(self) -> str: ...
    @property
    def class_name(self) -> str: ...
    @property
    def orientation_bin(self) -> int: ...
    @property
    def classification(self) -> Classification: ...
    @property
    def detection(self) -> Detection: ...
    @property
    def affordance_threshold(self) -> float: ...
    @property
    def epsilon(self) -> float | None: ...
    @property
    def contacts(self) -> _F64 | None: ...
    @property
    def contact_normals(self) -> _F64 | None: ...
    @property
    def contact_indices(self) -> _I64 | None: ...
    @property
    def joints(self) -> _F64 | None: ...
    @property
    def palm_pose(self) -> _F64 | None: ...
    @property
    def approach(self) -> _F64 | None: ...
    @property
    def approach_error_deg(self) -> float | None: ...
    @property
    def preferred_approach(self) -> _F64 | None: ...
    @property
    def approach_tolerance_deg(self) -> float | None: ...
    @property
    def contacts_in_allowed_region(self) -> bool | None: ...
    @property
    def arm_reachable(self) -> bool | None: ...
    @property
    def arm_joints(self) -> _F64 | None: ...
    @property
    def ik_residual_m(self) -> float | None: ...
    @property
    def planner_points(self) -> _F64: ...
    @property
    def planner_indices(self) -> _I64: ...
    @property
    def affords(self) -> npt.NDArray[np.bool_]: ...
    @property
    def allowed(self) -> npt.NDArray[np.bool_]: ...
    @property
    def collision_source(self) -> str: ...
    @property
    def timings(self) -> dict[str, float]: ...
    @property
    def settle(self) -> SettleResult | None: ...

@final
class Pipeline:
    def __new__(
        cls, weights: str | PathLike[str] | None = None, affordance_thresholds: float | dict[str, float] | None = None
    ) -> Pipeline: ...
    @property
    def affordance_thresholds(self) -> dict[str, float]: ...
    def detect(
        self,
        mesh_or_points: _Object,
        task: str,
        normals: _F64 | None = None,
        *,
        seed: int = 0,
        partial: bool = False,
        view_seed: int = 0,
    ) -> Detection: ...
    def classify(
        self,
        mesh_or_points: _Object,
        normals: _F64 | None = None,
        *,
        seed: int = 0,
        partial: bool = False,
        view_seed: int = 0,
    ) -> Classification: ...
    def plan(
        self,
        mesh_or_points: _Object,
        task: str,
        seed: int = 0,
        normals: _F64 | None = None,
        *,
        log: str | PathLike[str] | None = None,
        partial: bool = False,
        view_seed: int = 0,
    ) -> GraspResult: ...
    def grasp(
        self,
        mesh_or_points: _Object,
        task: str,
        seed: int = 0,
        log: str | PathLike[str] | None = None,
        partial: bool = False,
        view_seed: int = 0,
        *,
        normals: _F64 | None = None,
    ) -> GraspResult: ...
