//! Properties of VOXELIZE and GET-VOXEL, quarter turns, window extraction and coverage, voxel
//! labels and part crops.

use affgrasp_geometry::{Point, PointCloud};
use affgrasp_voxel::*;
use proptest::prelude::*;

fn cloud_strategy() -> impl Strategy<Value = Vec<Point>> {
    prop::collection::vec((-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64), 2..300)
        .prop_map(|v| v.into_iter().map(|(x, y, z)| Point::new(x * 0.3, y * 0.1 + 0.5, z * 0.05)).collect())
}

proptest! {
    /// VOXELIZE keeps every point in its voxel: GET-VOXEL returns an occupied voxel whose box
    /// holds the point, and the longest side spans the grid.
    #[test]
    fn every_point_lies_in_its_occupied_voxel(points in cloud_strategy()) {
        let cloud = PointCloud::new(points.clone()).unwrap();
        prop_assume!(cloud.validate_object().is_ok());
        let v = voxelize(&cloud).unwrap();
        let s = v.transform.voxel_size;
        for p in &points {
            let voxel = v.transform.voxel_of(p).expect("inside the grid");
            prop_assert!(v.grid.get(voxel));
            for a in 0..3 {
                let lo = v.transform.origin[a] + voxel[a] as f64 * s;
                prop_assert!(p[a] >= lo - 1e-9 && p[a] <= lo + s + 1e-9, "axis {a}: {} not in [{lo}, {}]", p[a], lo + s);
            }
            let back = v.transform.voxel_centre(voxel);
            prop_assert!((back - p).amax() <= s / 2.0 + 1e-9);
        }
        let (lo, hi) = cloud.aabb().unwrap();
        prop_assert!(((hi - lo).max() - s * GRID as f64).abs() < 1e-9);
    }

    /// A quarter turn of a cloud's grid is the grid of the cloud turned by 90° about the vertical
    /// axis through its box centre (what lets the CO-CNN read one object in four poses), and four
    /// turns give the grid back.
    #[test]
    fn a_quarter_turn_of_the_grid_is_the_grid_of_the_turned_cloud(points in cloud_strategy()) {
        let cloud = PointCloud::new(points.clone()).unwrap();
        prop_assume!(cloud.validate_object().is_ok());
        let (lo, hi) = cloud.aabb().unwrap();
        let c = nalgebra::center(&lo, &hi);
        let turned: Vec<Point> = points.iter().map(|p| Point::new(c.x - (p.y - c.y), c.y + (p.x - c.x), p.z)).collect();
        let grid = voxelize(&cloud).unwrap().grid;
        prop_assert_eq!(grid.quarter_turns(1), voxelize(&PointCloud::new(turned).unwrap()).unwrap().grid);
        prop_assert_eq!(grid.quarter_turns(4), grid.clone());
        prop_assert_eq!(grid.quarter_turns(1).quarter_turns(3), grid);
    }

    /// The windows' nearest-neighbour rescale reads exactly the source voxels it should.
    #[test]
    fn extract_reads_the_window(seed in 0u64..1000, which in 0usize..240) {
        let mut grid = VoxelGrid::empty();
        let mut x = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
        for _ in 0..2000 {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let i = (x >> 33) as usize % (GRID * GRID * GRID);
            grid.set(VoxelGrid::voxel(i));
        }
        let w = sliding_windows()[which];
        let out = w.extract(&grid);
        for i in [0usize, 17, 1234, 99_999, GRID * GRID * GRID - 1] {
            let o = VoxelGrid::voxel(i);
            let src = [0, 1, 2].map(|a| w.start[a] + ((o[a] as f64 + 0.5) * w.size as f64 / GRID as f64).floor() as usize);
            prop_assert!(w.contains(src));
            prop_assert_eq!(out[i] != 0, grid.get(src));
        }
        prop_assert_eq!(w.is_empty_in(&grid), !grid.occupied().any(|v| w.contains(v)));
    }
}

#[test]
fn a_quarter_turn_moves_x_towards_y() {
    let mut grid = VoxelGrid::empty();
    grid.set([GRID - 1, 3, 7]);
    let turned = grid.quarter_turns(1);
    assert_eq!(turned.occupied().collect::<Vec<_>>(), vec![[GRID - 4, GRID - 1, 7]]);
    assert_eq!(grid.quarter_turns(2).occupied().collect::<Vec<_>>(), vec![[0, GRID - 4, 7]]);
}

#[test]
fn windows_cover_every_voxel_at_every_size() {
    let windows = sliding_windows();
    assert_eq!(windows.len(), 240);
    for size in WINDOW_SIZES {
        let mut covered = vec![false; GRID * GRID * GRID];
        for w in windows.iter().filter(|w| w.size == size) {
            for (i, c) in covered.iter_mut().enumerate() {
                if w.contains(VoxelGrid::voxel(i)) {
                    *c = true;
                }
            }
        }
        assert!(covered.iter().all(|&c| c), "size {size} leaves voxels uncovered");
    }
}

#[test]
fn neighbouring_windows_overlap_by_at_least_thirty_percent() {
    for size in WINDOW_SIZES {
        let starts = window_starts(size);
        assert_eq!(*starts.last().unwrap(), GRID - size, "flush with the far face");
        for pair in starts.windows(2) {
            let overlap = (pair[0] + size - pair[1]) as f64 / size as f64;
            assert!(overlap >= MIN_OVERLAP, "λ={size}: starts {pair:?} overlap {overlap}");
        }
    }
    let per_axis: Vec<usize> = WINDOW_SIZES.iter().map(|&s| window_starts(s).len()).collect();
    assert_eq!(per_axis, vec![5, 4, 3, 2, 2, 2]);
}

#[test]
fn voxelize_rejects_unusable_clouds() {
    assert!(voxelize(&PointCloud::new(vec![]).unwrap()).is_err());
    assert!(voxelize(&PointCloud::new(vec![Point::new(1., 1., 1.)]).unwrap()).is_err());
    assert!(voxelize(&PointCloud::new(vec![Point::new(1., 1., 1.); 5]).unwrap()).is_err());
    // A flat cloud has a volume of zero but a usable extent.
    let flat = PointCloud::new(vec![Point::new(0., 0., 0.), Point::new(0.1, 0.1, 0.)]).unwrap();
    assert_eq!(voxelize(&flat).unwrap().grid.occupied_count(), 2);
}

#[test]
fn voxel_labels_take_the_majority() {
    let t = GridTransform::centred(&Point::origin(), 0.01).unwrap();
    let pts =
        vec![Point::new(0.001, 0.001, 0.001), Point::new(0.002, 0.002, 0.002), Point::new(0.003, 0.001, 0.001), Point::new(0.1, 0.1, 0.1)];
    let labels = voxel_labels(&pts, &[3, 1, 3, 5], &t).unwrap();
    assert_eq!(labels[VoxelGrid::index(t.voxel_of(&pts[0]).unwrap())], 3);
    assert_eq!(labels[VoxelGrid::index(t.voxel_of(&pts[3]).unwrap())], 5);
    assert_eq!(labels.iter().filter(|&&l| l != 0).count(), 2);
    assert!(voxel_labels(&pts, &[1, 2], &t).is_err());
}

#[test]
fn part_crop_fills_the_grid_and_keeps_aspect() {
    use rand::SeedableRng;
    // An object made of two bars; the part is the thin one along x.
    let mut pts = Vec::new();
    let mut part = Vec::new();
    for i in 0..400 {
        let t = i as f64 / 399.0;
        pts.push(Point::new(-0.1 + 0.1 * t, 0.0, 0.0));
        part.push(true);
        pts.push(Point::new(0.0 + 0.1 * t, 0.02 * (t * 7.0).sin(), 0.01));
        part.push(false);
    }
    let obj = voxelize(&PointCloud::new(pts.clone()).unwrap()).unwrap();
    let crop = part_crop(&pts, &part, &obj.transform, None).unwrap();
    let xs: Vec<usize> = crop.occupied().map(|v| v[0]).collect();
    assert_eq!((*xs.iter().min().unwrap(), *xs.iter().max().unwrap()), (0, GRID - 1), "longest side spans the grid");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let a = part_crop(&pts, &part, &obj.transform, Some((&CropAugmentation::default(), &mut rng))).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let b = part_crop(&pts, &part, &obj.transform, Some((&CropAugmentation::default(), &mut rng))).unwrap();
    assert_eq!(a, b, "seeded augmentation is reproducible");
    assert_ne!(a, crop);
    assert!(matches!(part_crop(&pts, &vec![false; pts.len()], &obj.transform, None), Err(VoxelError::EmptyPart)));
}
