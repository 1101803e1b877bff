use crate::mesh::bounding_box;
use crate::{GeometryError, Point, Vector};

/// Points in metres with optional unit normals (outward), e.g. the paper's dense cloud `O`.
#[derive(Debug, Clone, PartialEq)]
pub struct PointCloud {
    points: Vec<Point>,
    normals: Option<Vec<Vector>>,
}

impl PointCloud {
    /// A cloud from points; fails on NaN or infinite coordinates.
    pub fn new(points: Vec<Point>) -> Result<Self, GeometryError> {
        check_finite(&points, "point cloud")?;
        Ok(Self { points, normals: None })
    }

    /// A cloud with one normal per point; fails on non-finite values or a length mismatch.
    pub fn with_normals(points: Vec<Point>, normals: Vec<Vector>) -> Result<Self, GeometryError> {
        check_finite(&points, "point cloud")?;
        if normals.len() != points.len() {
            return Err(GeometryError::Parameter {
                name: "normals",
                reason: format!("{} normals for {} points", normals.len(), points.len()),
            });
        }
        if let Some(index) = normals.iter().position(|n| !n.iter().all(|c| c.is_finite())) {
            return Err(GeometryError::NonFinite { what: "normals", index });
        }
        Ok(Self { points, normals: Some(normals) })
    }

    /// The points.
    pub fn points(&self) -> &[Point] {
        &self.points
    }

    /// The normals, when known.
    pub fn normals(&self) -> Option<&[Vector]> {
        self.normals.as_deref()
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// True when the cloud has no point.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Axis-aligned bounding box, or `None` for an empty cloud.
    pub fn aabb(&self) -> Option<(Point, Point)> {
        (!self.points.is_empty()).then(|| bounding_box(&self.points))
    }

    /// Checks that the cloud can describe an object: at least two points and a bounding box
    /// with non-zero extent along at least one axis.
    pub fn validate_object(&self) -> Result<(), GeometryError> {
        if self.points.len() < 2 {
            return Err(GeometryError::TooSmall { what: "point cloud", count: self.points.len(), unit: "points", min: 2 });
        }
        let (lo, hi) = bounding_box(&self.points);
        let ext = hi - lo;
        if ext.max() <= 1e-9 {
            return Err(GeometryError::Degenerate { extent: [ext.x, ext.y, ext.z] });
        }
        Ok(())
    }
}

fn check_finite(points: &[Point], what: &'static str) -> Result<(), GeometryError> {
    match points.iter().position(|p| !p.coords.iter().all(|c| c.is_finite())) {
        Some(index) => Err(GeometryError::NonFinite { what, index }),
        None => Ok(()),
    }
}
