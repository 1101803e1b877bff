//! An object's footprint on the table: the convex hull of its points seen from above.

use affgrasp_geometry::Point;

/// The convex hull of the points' (x, y), counter-clockwise (Andrew's monotone chain).
pub(crate) fn convex_hull_xy(points: &[&Point]) -> Vec<[f64; 2]> {
    let mut q: Vec<[f64; 2]> = points.iter().map(|p| [p.x, p.y]).collect();
    q.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    q.dedup();
    if q.len() < 3 {
        return q;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * q.len());
    for pass in 0..2 {
        let start = hull.len();
        let ordered: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 { Box::new(q.iter()) } else { Box::new(q.iter().rev()) };
        for &p in ordered {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// Whether (x, y) lies inside the counter-clockwise convex polygon `hull` or within `margin` of
/// it (the hull of samples of a curved outline cuts inside the curve between its corners).
pub(crate) fn inside(hull: &[[f64; 2]], x: f64, y: f64, margin: f64) -> bool {
    hull.len() >= 3
        && (0..hull.len()).all(|i| {
            let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
            let edge = (b[0] - a[0]).hypot(b[1] - a[1]);
            (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]) >= -margin * edge
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hull_of_a_square_with_inner_points_is_its_corners_and_holds_its_inside() {
        let pts: Vec<Point> =
            [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.5, 0.5), (0.2, 0.7)].iter().map(|&(x, y)| Point::new(x, y, 0.0)).collect();
        let refs: Vec<&Point> = pts.iter().collect();
        let hull = convex_hull_xy(&refs);
        assert_eq!(hull.len(), 4, "{hull:?}");
        assert!(inside(&hull, 0.3, 0.9, 0.0) && !inside(&hull, 1.1, 0.5, 0.0) && !inside(&hull, -0.01, 0.5, 0.0));
        assert!(inside(&hull, -0.01, 0.5, 0.02) && !inside(&hull, -0.03, 0.5, 0.02), "the margin");
    }
}
