//! Fixed-seed behaviour of the planner on generated objects with ground-truth constraints.

use affgrasp_core::{ObjectClass, OrientationBin, Task};
use affgrasp_eval::scenes::scene;
use affgrasp_planner::{plan, plan_with, Acceptance, ArmCheck, PlanOutcome, PlannerError, PlannerParams, PlannerRobot};
use affgrasp_robot::Opening;
use nalgebra::Vector3;

const POINTS: usize = 1024;
const THETA_DEG: f64 = 30.0;

fn bin(b: u32) -> OrientationBin {
    OrientationBin::new(b).unwrap()
}

#[test]
fn knife_for_cut_puts_all_contacts_on_the_handle() {
    let robot = PlannerRobot::new().unwrap();
    let s = scene(ObjectClass::Knife, Task::Cut, 0, bin(18), POINTS, THETA_DEG).unwrap();
    // The contact constraint alone, so the arm is checked only at the end: this 10 mm knife lying
    // flat has no fingertip grasp the arm executes above the table (docs/constraints.md).
    let params = PlannerParams { arm_check: ArmCheck::AtEnd, ..PlannerParams::default() };
    let report = plan(&s.problem, &params, &robot).unwrap();
    let grasp = report.outcome.grasp().unwrap_or_else(|| panic!("no grasp: {:?}", report.outcome));
    // The blade affords cutting; every contact must be on a non-cutting (handle) face.
    assert!(s.affords.iter().any(|&a| a), "the knife has blade points");
    for &i in &grasp.contacts {
        assert!(!s.affords[i], "contact {i} lies on the blade");
    }
    assert!(grasp.epsilon > 0.0);
    assert!(grasp.approach_angle_deg.unwrap() <= THETA_DEG);
}

#[test]
fn pan_for_support_approaches_from_above_the_table() {
    // a_n(pan, support) = −z: the hand moves down onto the handle, from the side away from the table.
    let robot = PlannerRobot::new().unwrap();
    let s = scene(ObjectClass::Pan, Task::Support, 0, bin(9), POINTS, THETA_DEG).unwrap();
    let report = plan(&s.problem, &PlannerParams::default(), &robot).unwrap();
    let grasp = report.outcome.grasp().unwrap_or_else(|| panic!("no grasp: {:?}", report.outcome));
    let down = grasp.approach.dot(&-Vector3::z());
    assert!(down >= THETA_DEG.to_radians().cos() - 1e-12, "e·(−z) = {down}");
    assert!(grasp.palm_pose.translation.vector.z > s.problem.table_z(), "the palm is above the table");
    for &i in &grasp.contacts {
        assert!(!s.affords[i], "contact {i} lies on the supporting surface");
    }
}

/// The cap is a caller's choice (none by default: the budget is work); when set it ends the run
/// between batches and says so.
#[test]
fn a_wall_clock_cap_ends_the_search_after_its_first_batch_and_says_so() {
    assert_eq!(PlannerParams::default().wall_clock_cap, None, "no wall-clock cap by default");
    let robot = PlannerRobot::new().unwrap();
    // The 10 mm knife lying flat: no grasp the arm executes in the first batch (see above).
    let s = scene(ObjectClass::Knife, Task::Cut, 0, bin(18), POINTS, THETA_DEG).unwrap();
    let params = PlannerParams { wall_clock_cap: Some(std::time::Duration::ZERO), ..PlannerParams::default() };
    let report = plan(&s.problem, &params, &robot).unwrap();
    assert!(matches!(report.outcome, PlanOutcome::WallClockCap { .. }), "{:?}", report.outcome);
    assert_eq!(report.outcome.reason(), "wall-clock safety cap reached");
}

#[test]
fn empty_contact_set_returns_no_allowed_contact_region() {
    let robot = PlannerRobot::new().unwrap();
    let s = scene(ObjectClass::Knife, Task::Cut, 0, bin(0), 256, THETA_DEG).unwrap();
    let problem = s.problem.with_constraints(vec![false; s.affords.len()], s.problem.approach().copied()).unwrap();
    let report = plan(&problem, &PlannerParams::default(), &robot).unwrap();
    assert_eq!(report.outcome, PlanOutcome::NoAllowedContactRegion { allowed_points: 0 });
    assert_eq!(report.outcome.reason(), "no allowed contact region");
}

#[test]
fn a_contact_set_against_the_table_top_returns_no_contact_above_the_table() {
    let robot = PlannerRobot::new().unwrap();
    let s = scene(ObjectClass::Knife, Task::Cut, 0, bin(0), 512, THETA_DEG).unwrap();
    // Only the knife's lowest 2 mm, where no pad 5 mm from its fingertip reaches a point without
    // the fingertip in the table.
    let table_z = s.problem.table_z();
    let low: Vec<bool> = s.problem.points().iter().map(|p| p.z < table_z + 0.002).collect();
    let allowed_points = low.iter().filter(|&&a| a).count();
    assert!(allowed_points >= 3, "{allowed_points} points in the lowest 2 mm");
    let problem = s.problem.with_constraints(low, s.problem.approach().copied()).unwrap();
    let report = plan(&problem, &PlannerParams::default(), &robot).unwrap();
    assert_eq!(report.outcome, PlanOutcome::NoContactAboveTable { allowed_points });
    assert_eq!(report.stats.below_table_points, allowed_points);
    assert_eq!(report.outcome.reason(), "no point of the allowed region that a fingertip reaches above the table");
}

#[test]
fn same_seed_gives_the_same_grasp_twice_and_at_one_or_two_threads() {
    let robot = PlannerRobot::new().unwrap();
    let s = scene(ObjectClass::Can, Task::Pour, 0, bin(5), 512, THETA_DEG).unwrap();
    let params = PlannerParams { seed: 11, ..PlannerParams::default() };
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| plan(&s.problem, &params, &robot).unwrap().outcome)
    };
    let first = on(1);
    assert!(first.grasp().is_some(), "no grasp: {first:?}");
    assert_eq!(on(1), first);
    assert_eq!(on(2), first);
}

#[test]
fn another_seed_explores_differently() {
    // Guards the determinism test against a planner that ignores its seed.
    let robot = PlannerRobot::new().unwrap();
    let s = scene(ObjectClass::Can, Task::Pour, 0, bin(5), 512, THETA_DEG).unwrap();
    let run = |seed| plan(&s.problem, &PlannerParams { seed, ..PlannerParams::default() }, &robot).unwrap();
    let a = run(1);
    let b = run(2);
    assert_ne!(a.stats.search.evaluations + a.stats.search.cache_hits, 0);
    assert!(a.outcome != b.outcome || a.stats.search != b.stats.search, "seeds 1 and 2 searched identically");
}

/// The caller's check is offered one candidate at a time with every opening the arm reaches it
/// with, in the ladder's order; each grasp it turns down counts, and no offer holds more grasps
/// than the refusals left.
#[test]
fn the_acceptance_check_is_offered_each_candidate_with_its_openings_and_every_refusal_counts() {
    let robot = PlannerRobot::new().unwrap();
    let s = scene(ObjectClass::Pan, Task::Support, 0, bin(9), POINTS, THETA_DEG).unwrap();
    for max in [1, 8] {
        let params = PlannerParams { max_acceptance_attempts: max, approach_tilt_steps: 0, ..PlannerParams::default() };
        let mut offers: Vec<Vec<Opening>> = Vec::new();
        let report = plan_with(&s.problem, &params, &robot, |offer| {
            assert!(!offer.is_empty() && offer.iter().all(|g| g.palm_pose == offer[0].palm_pose), "one candidate an offer");
            offers.push(offer.iter().map(|g| g.arm.opening).collect());
            Ok::<Acceptance, PlannerError>(Acceptance::Refuse)
        })
        .unwrap();
        for openings in &offers {
            let rungs: Vec<usize> = openings.iter().map(|o| Opening::LADDER.iter().position(|l| l == o).unwrap()).collect();
            assert!(rungs.windows(2).all(|w| w[0] < w[1]), "in the ladder's order: {openings:?}");
        }
        let offered: usize = offers.iter().map(Vec::len).sum();
        let PlanOutcome::AllCandidatesRejected { rejections } = report.outcome else { panic!("{:?}", report.outcome) };
        assert_eq!(rejections.not_accepted, offered, "every grasp turned down counts");
        assert_eq!(offered, max, "the run ends when the refusals are spent, the last offer cut to fit: {offers:?}");
    }
    // Taking the last grasp of the first offer counts the ones before it; a grasp past the offer is an error.
    let params = PlannerParams { approach_tilt_steps: 0, ..PlannerParams::default() };
    let mut first_len = 0;
    let report = plan_with(&s.problem, &params, &robot, |offer| {
        first_len = offer.len();
        Ok::<Acceptance, PlannerError>(Acceptance::Take(offer.len() - 1))
    })
    .unwrap();
    assert!(report.outcome.grasp().is_some());
    assert_eq!(report.stats.rejections.not_accepted, first_len - 1);
    let err = plan_with(&s.problem, &params, &robot, |offer| Ok::<Acceptance, PlannerError>(Acceptance::Take(offer.len()))).unwrap_err();
    assert!(matches!(err, PlannerError::InvalidInput { name: "accept", .. }), "{err}");
}
