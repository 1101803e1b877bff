use crate::DatasetError;
use affgrasp_core::{ObjectClass, OrientationBin};
use affgrasp_geometry::{
    partial_view, rotate_about_z, sample_surface, scan_like, table_top_view, viewpoint_on_sphere, CameraParams, Point, ScanLike,
    TableTopCamera, DENSE_SURFACE_POINTS,
};
use affgrasp_voxel::{voxel_labels, voxelize, GridTransform, VoxelGrid};

/// How an object is seen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum View {
    /// The whole surface, densely sampled.
    Full,
    /// A virtual depth camera from the viewpoint drawn from `view_seed`.
    Partial {
        /// Seeds the viewpoint on the unit sphere and the camera's depth noise.
        view_seed: u64,
    },
    /// A structured-light depth camera looking down at the object resting on a table, from the
    /// pose drawn from `view_seed`, with the sensor's noise ([`affgrasp_geometry::table_top_view`]):
    /// the scan-like input of a robot's camera.
    TableTop {
        /// Seeds the camera pose and the sensor's noise.
        view_seed: u64,
    },
    /// The whole surface as a real scan sees it, sparser, unevenly dense, with holes and noise
    /// ([`affgrasp_geometry::scan_like`]).
    Scan {
        /// Seeds the degradations and the surface sampling.
        view_seed: u64,
    },
}

/// One sample to make: an instance, its rotation, and the view.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SampleSpec {
    /// The object's class.
    pub class: ObjectClass,
    /// The generator seed of the instance: `affgrasp_synth::generate(class, instance)`.
    pub instance: u64,
    /// The rotation about +z applied to the nominal pose before the object is seen.
    pub orientation: OrientationBin,
    /// Whether the whole surface or one camera's view is seen.
    pub view: View,
}

impl SampleSpec {
    /// A spec, checking the orientation bin.
    pub fn new(class: ObjectClass, instance: u64, orientation: u32, view: View) -> Result<Self, DatasetError> {
        Ok(Self { class, instance, orientation: OrientationBin::new(orientation)?, view })
    }
}

/// Sampling density and camera settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleParams {
    /// Points drawn on the surface of a full view.
    pub surface_points: usize,
    /// The partial-view camera.
    pub camera: CameraParams,
    /// The table-top camera of [`View::TableTop`].
    pub table_top: TableTopCamera,
    /// The degradations of [`View::Scan`].
    pub scan: ScanLike,
}

impl Default for SampleParams {
    fn default() -> Self {
        Self {
            surface_points: DENSE_SURFACE_POINTS,
            camera: CameraParams::default(),
            table_top: TableTopCamera::default(),
            scan: ScanLike::default(),
        }
    }
}

/// A made sample: the points seen (with their labels), the voxel grid, and per-voxel labels.
#[derive(Debug, Clone)]
pub struct Sample {
    /// What was made.
    pub spec: SampleSpec,
    /// The points seen, in the rotated object's frame (metres).
    pub points: Vec<Point>,
    /// The affordance id of each point's part.
    pub point_labels: Vec<u8>,
    /// Which part of the generated object each point lies on.
    pub point_parts: Vec<u16>,
    /// VOXELIZE of the points: the networks' input.
    pub grid: VoxelGrid,
    /// The fit between the points' metres and the grid's voxels.
    pub transform: GridTransform,
    /// Majority affordance id per voxel (0 for none or empty).
    pub labels: Vec<u8>,
}

/// Generates, rotates, views and voxelizes one sample. A pure function of `spec` and `params`.
pub fn make_sample(spec: &SampleSpec, params: &SampleParams) -> Result<Sample, DatasetError> {
    let object = affgrasp_synth::generate(spec.class, spec.instance)?;
    let mesh = rotate_about_z(&object.mesh, spec.orientation.angle_rad());
    let (cloud, faces) = match spec.view {
        View::Full => {
            let s = sample_surface(&mesh, params.surface_points, spec.instance)?;
            (s.cloud, s.faces)
        }
        View::Partial { view_seed } => {
            let v = partial_view(&mesh, &viewpoint_on_sphere(view_seed), &params.camera, view_seed)?;
            (v.cloud, v.faces)
        }
        View::TableTop { view_seed } => {
            let v = table_top_view(&mesh, &params.table_top, view_seed)?;
            (v.cloud, v.faces)
        }
        View::Scan { view_seed } => {
            let s = scan_like(&mesh, &params.scan, view_seed)?;
            (s.cloud, s.faces)
        }
    };
    let face_labels = object.face_affordances();
    let point_parts: Vec<u16> = faces.iter().map(|&f| object.face_parts[f as usize]).collect();
    let point_labels: Vec<u8> = faces.iter().map(|&f| face_labels[f as usize].id()).collect();
    let v = voxelize(&cloud)?;
    let labels = voxel_labels(cloud.points(), &point_labels, &v.transform)?;
    Ok(Sample { spec: *spec, points: cloud.points().to_vec(), point_labels, point_parts, grid: v.grid, transform: v.transform, labels })
}
