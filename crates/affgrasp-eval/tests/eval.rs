//! The evaluation's counting on hand-built grids and votes and on one generated knife: per-voxel
//! affordance counts, F1 and ROC with a threshold per task, the sliding windows' true labels and
//! their perfect-classifier ceiling, and the class and orientation metrics (symmetric classes
//! left out of orientation).

use affgrasp_cnn::{Architecture, CnnModel, NetworkWeights, PoolRounding};
use affgrasp_core::OrientationBin;
use affgrasp_core::{ObjectClass, Task};
use affgrasp_dataset::{SampleParams, SampleSpec, View};
use affgrasp_detect::{accumulate_scores, ClassCalibration, WindowVote};
use affgrasp_eval::affordance::{count_affordances, AffordanceCounts, ClassReader, THRESHOLDS};
use affgrasp_eval::classification::{report, Prediction};
use affgrasp_eval::metrics::Confusion;
use affgrasp_eval::windows::{add_windows, true_votes, window_labels};
use affgrasp_eval::EvalError;
use affgrasp_voxel::{VoxelGrid, Window, GRID};

#[test]
fn affordance_counts_score_only_the_tasks_an_object_has() {
    // A grid with two occupied voxels: one labelled pour, one labelled none.
    let mut grid = VoxelGrid::empty();
    grid.set([1, 1, 1]);
    grid.set([30, 30, 30]);
    let mut labels = vec![0u8; GRID * GRID * GRID];
    labels[VoxelGrid::index([1, 1, 1])] = Task::Pour.affordance().id();
    // One window votes pour over the first voxel only.
    let votes = [WindowVote { window: Window { size: 15, start: [0, 0, 0] }, probabilities: [0.0, 0.1, 0.1, 0.7, 0.1, 0.0] }];
    let mut c = AffordanceCounts::default();
    c.add_object(&accumulate_scores(&votes), &grid, &labels);
    let r = c.report(&[0.5; 5]).unwrap();
    assert_eq!(r.per_task["pour"].f1, 1.0, "the pour voxel found, the none voxel not");
    assert_eq!(r.per_task["cut"].voxels, 0, "tasks the object lacks are not scored");
    assert_eq!(r.overall_f1, 1.0);
    assert_eq!(r.roc.len(), THRESHOLDS.len());
    assert_eq!(r.roc[10].tpr, 0.0, "nothing exceeds ε = 1");
    let pour = &r.per_task_curves["pour"];
    assert_eq!(pour.len(), THRESHOLDS.len());
    assert_eq!(pour[5].f1, r.per_task["pour"].f1, "the curve at ε = 0.5 is the report's");
    assert_eq!((pour[10].f1, pour[10].tpr), (0.0, 0.0));
    // Pour alone occurs; its own Youden's J is already 1 at ε = 0 (the first of the ties).
    let per_task = c.youden_thresholds_per_task(0.7);
    assert_eq!(per_task, [0.7, 0.7, 0.7, 0.0, 0.7]);
    assert_eq!(c.mean_task_f1_at(&per_task).unwrap(), 1.0);
    assert_eq!(c.mean_task_f1_at(&[0.7, 0.7, 0.7, 1.0, 0.7]).unwrap(), 0.0, "nothing exceeds ε = 1");
}

/// One window of edge 15 at `start`, its winning output `slot` (task index, 5 for none) with
/// probability `p` (> 1/6), the rest shared by the other five.
fn vote(start: usize, slot: usize, p: f32) -> WindowVote {
    let mut probabilities = [(1.0 - p) / 5.0; 6];
    probabilities[slot] = p;
    WindowVote { window: Window { size: 15, start: [start; 3] }, probabilities }
}

#[test]
fn each_task_is_scored_at_its_own_threshold_chosen_by_its_f1() {
    // a: pour, scored pour 1. b: cut, scored cut 0.6 / (0.6 + 0.9) = 0.4. c: none, scored cut
    // 0.2 / (0.2 + 0.8) = 0.2. Cut is found only for 0.2 ≤ ε < 0.4; pour for any ε < 1.
    let mut grid = VoxelGrid::empty();
    let mut labels = vec![0u8; GRID * GRID * GRID];
    for (v, label) in [([1, 1, 1], Task::Pour.affordance().id()), ([20, 20, 20], Task::Cut.affordance().id()), ([40, 40, 40], 0)] {
        grid.set(v);
        labels[VoxelGrid::index(v)] = label;
    }
    let votes = [
        vote(0, Task::Pour.index(), 0.8),
        vote(17, Task::Cut.index(), 0.6),
        vote(17, 5, 0.9),
        vote(35, Task::Cut.index(), 0.2),
        vote(35, 5, 0.8),
    ];
    let mut c = AffordanceCounts::default();
    c.add_object(&accumulate_scores(&votes), &grid, &labels);

    let chosen = c.f1_thresholds_per_task(0.7);
    assert_eq!(chosen, [0.2, 0.7, 0.7, 0.0, 0.7], "the first threshold of each task's best F1; the fallback where a task is absent");
    let own = c.report(&chosen).unwrap();
    assert_eq!((own.per_task["cut"].f1, own.per_task["pour"].f1, own.mean_task_f1, own.overall_f1), (1.0, 1.0, 1.0, 1.0));
    assert_eq!(own.thresholds["cut"], 0.2);
    assert_eq!(own.thresholds["pour"], 0.0);
    let one = c.report(&[0.5; 5]).unwrap();
    assert_eq!((one.per_task["cut"].f1, one.per_task["pour"].f1, one.mean_task_f1), (0.0, 1.0, 0.5), "at one ε = 0.5 the blade is missed");
    assert_eq!(c.mean_task_f1_at(&chosen).unwrap(), own.mean_task_f1);
    let off_grid = [0.5, 0.25, 0.5, 0.5, 0.5];
    assert!(matches!(c.report(&off_grid), Err(EvalError::Threshold(e)) if e == 0.25), "nothing was counted at 0.25");
    assert!(matches!(c.mean_task_f1_at(&off_grid), Err(EvalError::Threshold(_))));
    // At ε = 0 the none voxel c is a false cut: F1 2/3, not the best.
    assert!((c.report(&[0.0; 5]).unwrap().per_task["cut"].f1 - 2.0 / 3.0).abs() < 1e-12);
}

#[test]
fn the_pipeline_counts_generated_objects() {
    let arch = Architecture::aff_cnn(PoolRounding::Ceil);
    let model = CnnModel::new(arch.clone(), NetworkWeights::random(&arch, 9).unwrap()).unwrap();
    let specs = [SampleSpec::new(ObjectClass::Knife, 1, 3, View::Full).unwrap()];
    let params = SampleParams { surface_points: 5000, ..Default::default() };
    let co_arch = Architecture::co_cnn(PoolRounding::Ceil);
    let co = CnnModel::new(co_arch.clone(), NetworkWeights::random(&co_arch, 4).unwrap()).unwrap();
    let classes = ClassReader { co: &co, calibration: ClassCalibration::IDENTITY };
    let counts = count_affordances(&model, &classes, &specs, &params, &affgrasp_eval::NoProgress).unwrap();
    assert_eq!(counts.affordances.objects, counts.affordances_without_class.objects);
    let r = counts.affordances.report(&[0.0; 5]).unwrap();
    assert_eq!(r.objects, 1);
    assert!(r.per_task["cut"].voxels > 0 && r.per_task["pound"].voxels > 0);
    for pair in r.roc.windows(2) {
        assert!(pair[1].tpr <= pair[0].tpr && pair[1].fpr <= pair[0].fpr, "rates fall as ε rises");
    }
    assert!(THRESHOLDS.contains(&counts.affordances.youden_threshold()));

    // Every non-empty window is counted once; a knife's windows show its blade (cut), its
    // handle (pound) and, for the windows over both, whichever has more voxels.
    let windows = &counts.windows;
    let truth: Vec<u64> = windows.counts.iter().map(|row| row.iter().sum()).collect();
    assert!(truth.iter().sum::<u64>() > 0 && truth.iter().sum::<u64>() <= 240);
    assert!(truth[Task::Cut.index()] > 0 && truth[Task::Pound.index()] > 0, "{truth:?}");
    assert_eq!(truth[Task::Pour.index()] + truth[5], 0, "{truth:?}");
    // A perfect window classifier separates the blade from the handle.
    let ceiling = counts.ceiling.report(&[0.5; 5]).unwrap();
    for task in ["cut", "pound"] {
        assert!(ceiling.per_task[task].f1 > 0.8, "ceiling {task} F1 {}", ceiling.per_task[task].f1);
    }
}

#[test]
fn true_votes_cast_the_majority_label_with_probability_one() {
    let mut grid = VoxelGrid::empty();
    let mut labels = vec![0u8; GRID * GRID * GRID];
    for x in 0..3 {
        grid.set([x, 0, 0]);
        labels[VoxelGrid::index([x, 0, 0])] = Task::Poke.affordance().id();
    }
    grid.set([45, 45, 45]);
    let window = |start| Window { size: 15, start };
    let votes = [
        WindowVote { window: window([0, 0, 0]), probabilities: [0.0; 6] },
        WindowVote { window: window([35, 35, 35]), probabilities: [0.0; 6] },
    ];
    let truth = true_votes(&votes, &grid, &labels).unwrap();
    assert_eq!(truth[0].probabilities, [0.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(truth[1].probabilities, [0.0, 0.0, 0.0, 0.0, 0.0, 1.0], "a window of unlabelled voxels is \"none\"");
    let mut confusion = Confusion::new(window_labels());
    add_windows(&mut confusion, &truth, &truth);
    assert_eq!(confusion.scores().accuracy, 1.0);
}

#[test]
fn symmetric_classes_are_left_out_of_orientation() {
    let bin = |b| OrientationBin::new(b).unwrap();
    let preds = [
        Prediction {
            class: ObjectClass::Can,
            orientation: bin(0),
            predicted_class: ObjectClass::Can,
            predicted_orientation: bin(18),
            class_probabilities: [0.1; 10],
        },
        Prediction {
            class: ObjectClass::Mug,
            orientation: bin(35),
            predicted_class: ObjectClass::Mug,
            predicted_orientation: bin(0),
            class_probabilities: [0.1; 10],
        },
        Prediction {
            class: ObjectClass::Mug,
            orientation: bin(4),
            predicted_class: ObjectClass::Pan,
            predicted_orientation: bin(4),
            class_probabilities: [0.1; 10],
        },
    ];
    let r = report(&preds);
    assert!((r.class.accuracy - 2.0 / 3.0).abs() < 1e-12);
    assert_eq!(r.orientation.samples, 2, "the can's orientation does not count");
    assert!((r.orientation.accuracy - 0.5).abs() < 1e-12);
    assert!((r.orientation_error_deg_mean - 5.0).abs() < 1e-12);
    assert_eq!(r.orientation_within_10_deg, 1.0);
}
