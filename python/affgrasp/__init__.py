"""affgrasp: affordance detection and task-specific grasping on numpy arrays.

The heavy lifting happens in the compiled module ``affgrasp._affgrasp`` (Rust); this package
re-exports it with a few conveniences. Units are metres; voxel grids are ``(50, 50, 50)`` uint8
arrays indexed ``[x, y, z]``.
"""

from ._affgrasp import (  # noqa: F401
    CLASSES,
    JOINT_NAMES,
    Classification,
    CnnModel,
    CnnModelError,
    GRID,
    TASKS,
    AffgraspError,
    Dataset,
    DatasetGenerationError,
    Detection,
    GeometryInputError,
    GraspQualityError,
    GraspResult,
    PartCrops,
    Pipeline,
    PipelineError,
    SettleResult,
    SynthesisError,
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
