"""affgrasp: affordance detection and task-specific grasping on numpy arrays.

The heavy lifting happens in the compiled module ``affgrasp._affgrasp`` (Rust); this package
re-exports it. Units are metres; voxel grids are ``(50, 50, 50)`` uint8 arrays indexed
``[x, y, z]``. Every method is described in docs/python.md and typed in ``_affgrasp.pyi``.
"""

from ._affgrasp import (  # noqa: F401
    CLASSES,
    DENSE_SURFACE_POINTS,
    GRID,
    JOINT_NAMES,
    ORIENTATION_BIN_COUNT,
    SYMMETRIC_CLASSES,
    TASKS,
    AffgraspError,
    Classification,
    CnnModel,
    CnnModelError,
    Dataset,
    DatasetGenerationError,
    Detection,
    GeometryInputError,
    GraspQualityError,
    GraspResult,
    ObjectClass,
    PartCrops,
    Pipeline,
    PipelineError,
    SettleResult,
    SynthesisError,
    Task,
    VocabularyInputError,
    VoxelGridError,
    __version__,
    extract_windows,
    ferrari_canny,
    load_mesh,
    load_point_cloud,
    partial_view,
    sample_surface,
    sliding_windows,
    synth,
    viewpoint_on_sphere,
    voxel_of,
    voxelize,
    window_labels,
)
