//! Samples, part crops and shards: reproducible, labelled where occupied, and readable back.

use affgrasp_core::{ObjectClass, Task};
use affgrasp_dataset::*;
use affgrasp_voxel::CropAugmentation;

#[test]
fn samples_are_reproducible_and_labelled() {
    for class in ObjectClass::ALL {
        let spec = SampleSpec::new(class, 3, 7, View::Full).unwrap();
        let a = make_sample(&spec, &SampleParams::default()).unwrap();
        let b = make_sample(&spec, &SampleParams::default()).unwrap();
        assert_eq!(a.grid, b.grid, "{class}: same spec, same grid");
        assert_eq!(a.labels, b.labels);
        // Every occupied voxel is labelled only where occupied.
        for (i, &l) in a.labels.iter().enumerate() {
            assert!(l == 0 || a.grid.cells()[i] == 1, "{class}: label on an empty voxel");
        }
        assert!(a.grid.occupied_count() > 200, "{class}: only {} voxels", a.grid.occupied_count());
    }
}

#[test]
fn partial_views_see_less_than_the_whole() {
    let full = make_sample(&SampleSpec::new(ObjectClass::Knife, 1, 0, View::Full).unwrap(), &SampleParams::default()).unwrap();
    let part =
        make_sample(&SampleSpec::new(ObjectClass::Knife, 1, 0, View::Partial { view_seed: 5 }).unwrap(), &SampleParams::default()).unwrap();
    assert!(part.points.len() < full.points.len());
    assert!(part.grid.occupied_count() > 100);
}

#[test]
fn scan_like_views_are_reproducible_labelled_and_keep_the_plan() {
    let plan = DatasetPlan { objects_per_class: 6, split: Split::Train, partial: false, epoch: 2 };
    let sphere = dataset_specs(&DatasetPlan { partial: true, ..plan });
    for view in [ScanView::TableTop, ScanView::Scan] {
        let specs = scan_view_specs(&plan, view);
        assert_eq!(specs.len(), sphere.len());
        for (s, p) in specs.iter().zip(&sphere) {
            assert_eq!((s.class, s.instance, s.orientation), (p.class, p.instance, p.orientation), "{view:?}: another plan");
            let (View::Partial { view_seed: a }, View::TableTop { view_seed: b } | View::Scan { view_seed: b }) = (p.view, s.view) else {
                panic!("{view:?}: {:?} from {:?}", s.view, p.view)
            };
            assert_eq!(a, b, "{view:?}: the view seed is kept");
        }
        for spec in specs.iter().step_by(7) {
            let a = make_sample(spec, &SampleParams::default()).unwrap();
            let b = make_sample(spec, &SampleParams::default()).unwrap();
            assert_eq!(a.grid, b.grid, "{spec:?}: same spec, same grid");
            assert!(a.grid.occupied_count() > 50, "{spec:?}: only {} voxels", a.grid.occupied_count());
            assert!(a.labels.iter().zip(a.grid.cells()).all(|(&l, &c)| l == 0 || c == 1), "{spec:?}: a label on an empty voxel");
            if view == ScanView::Scan {
                assert!(a.point_labels.iter().any(|&l| l > 0), "{spec:?}: the whole surface, yet no point on a part that affords a task");
            }
        }
    }
}

#[test]
fn the_table_top_camera_never_sees_a_mug_from_below() {
    // A mug stands upright on the table: the camera looks down from 20-60° and sees its inside
    // bottom and walls, never its base's underside.
    let spec = SampleSpec::new(ObjectClass::Mug, 4, 0, View::TableTop { view_seed: 11 }).unwrap();
    let s = make_sample(&spec, &SampleParams::default()).unwrap();
    let lowest = s.points.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
    let base = affgrasp_synth::generate(ObjectClass::Mug, 4).unwrap().mesh.aabb().0.z;
    assert!(lowest > base - 0.01, "a point {lowest} below the base at {base}");
    let underside = s.points.iter().filter(|p| p.z < base + 0.001).count();
    assert!(underside < s.points.len() / 50, "{underside} of {} points on the base's plane", s.points.len());
}

#[test]
fn crops_carry_the_part_tasks() {
    let s = make_sample(&SampleSpec::new(ObjectClass::Knife, 2, 0, View::Full).unwrap(), &SampleParams::default()).unwrap();
    let crops = part_crops(&s, 2, &CropAugmentation::default(), 0).unwrap();
    let tasks: Vec<Task> = crops.iter().map(|c| c.task).collect();
    assert!(tasks.contains(&Task::Cut) && tasks.contains(&Task::Pound), "{tasks:?}");
    assert_eq!(crops.len(), 6, "two parts × (1 plain + 2 augmented)");
    let mug = make_sample(&SampleSpec::new(ObjectClass::Mug, 2, 0, View::Full).unwrap(), &SampleParams::default()).unwrap();
    let mug_crops = part_crops(&mug, 0, &CropAugmentation::default(), 0).unwrap();
    assert_eq!(mug_crops.len(), 1, "only the body is cropped: the handle affords nothing");
    assert_eq!(mug_crops[0].task, Task::Pour);
}

#[test]
fn shards_round_trip_through_npy() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("shards");
    let options = ShardOptions {
        objects_per_class: 4,
        shard_size: 8,
        augmented_crops: 1,
        params: SampleParams { surface_points: 5000, ..Default::default() },
    };
    let index = write_shards(&dir, &options, &|_, _| {}).unwrap();
    let total: usize = index.shards.iter().map(|s| s.samples).sum();
    assert_eq!(total, 4 * 10 * 2, "every instance, full and partial");
    let first = &index.shards[0];
    let meta = affgrasp_geometry::io::read_npy(dir.join(format!("{}.meta.npy", first.prefix))).unwrap();
    assert_eq!(meta.shape, vec![first.samples, 5]);
    assert!(dir.join("index.json").exists());
}

/// Every file of `dir` but the shard records, by name, with its bytes.
fn files_of(dir: &std::path::Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap()))
        .collect()
}

#[test]
fn a_rerun_keeps_intact_shards_remakes_damaged_or_missing_ones_and_writes_the_same_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let options = ShardOptions {
        objects_per_class: 2,
        shard_size: 4,
        augmented_crops: 0,
        params: SampleParams { surface_points: 3000, ..Default::default() },
    };
    let whole = tmp.path().join("whole");
    let index = write_shards(&whole, &options, &|_, _| {}).unwrap();
    assert_eq!(index.kept_shards, 0);
    let shards = index.shards.len();
    assert!(shards >= 4, "{shards} shards");

    // An interrupted run: the index not yet written, one shard's grids damaged, one shard missing.
    let resumed = tmp.path().join("resumed");
    write_shards(&resumed, &options, &|_, _| {}).unwrap();
    std::fs::remove_file(resumed.join("index.json")).unwrap();
    let damaged = resumed.join(format!("{}.grids.npy", index.shards[1].prefix));
    let mut bytes = std::fs::read(&damaged).unwrap();
    *bytes.last_mut().unwrap() ^= 1;
    std::fs::write(&damaged, bytes).unwrap();
    for suffix in ["grids.npy", "labels.npy", "meta.npy", "done.json"] {
        std::fs::remove_file(resumed.join(format!("{}.{suffix}", index.shards[2].prefix))).unwrap();
    }
    let again = write_shards(&resumed, &options, &|_, _| {}).unwrap();
    assert_eq!(again.kept_shards, shards - 2, "all but the damaged and the missing shard are kept");
    assert_eq!(files_of(&resumed), files_of(&whole), "the resumed folder is the uninterrupted one, byte for byte");

    // Other options keep nothing: the shards would hold other bytes.
    let other = ShardOptions { params: SampleParams { surface_points: 2000, ..options.params }, ..options };
    assert_eq!(write_shards(&resumed, &other, &|_, _| {}).unwrap().kept_shards, 0);
}

#[test]
fn regression_a_rerun_with_other_options_interrupted_leaves_no_index_of_the_old_run() {
    let tmp = tempfile::tempdir().unwrap();
    let options = ShardOptions {
        objects_per_class: 1,
        shard_size: 4,
        augmented_crops: 0,
        params: SampleParams { surface_points: 2000, ..Default::default() },
    };
    write_shards(tmp.path(), &options, &|_, _| {}).unwrap();
    assert!(tmp.path().join("index.json").exists());
    // A rerun with other options stopped after its first shard (a panic in the progress callback
    // stands in for the kill).
    let other = ShardOptions { params: SampleParams { surface_points: 1500, ..options.params }, ..options };
    let stopped = std::panic::catch_unwind(|| write_shards(tmp.path(), &other, &|_, _| panic!("killed")));
    assert!(stopped.is_err(), "the run was stopped");
    assert!(!tmp.path().join("index.json").exists(), "the folder is mixed: no index may say it is whole");
}
