//! Object placements of the workcell.

use affgrasp_robot::Workcell;

#[test]
fn placements_cover_the_region_centre_first_and_stay_inside() {
    let cell = Workcell::default();
    let placements = cell.placements(5, 5);
    assert_eq!(placements.len(), 25);
    assert_eq!(placements[0], cell.default_object_xy());
    for &(x, y) in &placements {
        cell.object_pose(x, y, 0.0, -0.05).expect("every placement lies in the region");
    }
    assert!(placements.contains(&(cell.object_x.1, cell.object_y.0)), "corners included");
    let d = |p: &(f64, f64)| (p.0 - 0.5).hypot(p.1);
    assert!(placements.windows(2).all(|w| d(&w[0]) <= d(&w[1])), "nearest the centre first");
    assert_eq!(cell.placements(1, 1), vec![cell.default_object_xy()]);
}
