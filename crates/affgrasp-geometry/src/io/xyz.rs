use super::malformed;
use crate::{GeometryError, Point, PointCloud, Vector};
use std::path::Path;

/// `x y z` (or `x y z nx ny nz`) per line, whitespace- or comma-separated; `#` starts a comment.
pub(super) fn parse(bytes: &[u8], path: &Path) -> Result<PointCloud, GeometryError> {
    let text = std::str::from_utf8(bytes).map_err(|_| malformed(path, "XYZ", "not UTF-8 text"))?;
    let mut points = Vec::new();
    let mut normals = Vec::new();
    let mut columns = None;
    for (lineno, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let values: Vec<f64> = line
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|s| !s.is_empty())
            .map(|s| s.parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| malformed(path, "XYZ", format!("line {}: {e}", lineno + 1)))?;
        let n = values.len();
        if n != 3 && n != 6 {
            return Err(malformed(path, "XYZ", format!("line {}: expected 3 or 6 numbers, found {n}", lineno + 1)));
        }
        if *columns.get_or_insert(n) != n {
            return Err(malformed(path, "XYZ", format!("line {}: mixes 3- and 6-column rows", lineno + 1)));
        }
        points.push(Point::new(values[0], values[1], values[2]));
        if n == 6 {
            normals.push(Vector::new(values[3], values[4], values[5]));
        }
    }
    if normals.is_empty() {
        PointCloud::new(points)
    } else {
        PointCloud::with_normals(points, normals)
    }
}
