//! The measurement behind the tilt of a horizontal nominal approach (`docs/constraints.md`): for
//! every (class, task) whose a_n is horizontal, generated training-split objects resting on the
//! workcell's table at the default spot, planned with the arm checked only at the end (so the
//! search ignores the arm) inside the nominal cone D and inside D tilted down by θ. Reported per
//! pair: grasps found, how many of them the KR5 reaches without contact, and for the rest what
//! the deepest contact is (link, what it meets, depth).
//!
//! Then, for the rotationally symmetric classes, grasps found with the arm in the search when D is
//! the band of elevations (the default) and when it is a cone about the orientation bin's
//! azimuth: generated instances 1–2, bins 0, 9, 18, 27.
//!
//! `cargo run --release -p affgrasp-eval --example nominal_approach_on_table`

use affgrasp_constraints::{afforded_tasks, nominal_approach, ApproachConstraint};
use affgrasp_core::{ObjectClass, OrientationBin};
use affgrasp_eval::scenes::scene;
use affgrasp_planner::{plan, ArmCheck, PlannerParams, PlannerRobot};
use affgrasp_robot::{ArmPhase, ArmScene};
use std::collections::BTreeMap;

/// Objects per pair (generator seeds 1000.., the training split's range, never the test split).
const OBJECTS: u64 = 6;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let robot = PlannerRobot::new()?;
    let params = PlannerParams { arm_check: ArmCheck::AtEnd, approach_tilt_steps: 0, ..PlannerParams::default() };
    println!("| class / task | D | grasps found | reached by the arm | deepest contact of the unreached (median depth) |");
    println!("|---|---|---|---|---|");
    for class in ObjectClass::ALL {
        for task in afforded_tasks(class) {
            if nominal_approach(class, task)?.z.abs() > 1e-9 {
                continue;
            }
            for tilt in [0.0, 30.0] {
                let (mut found, mut reached) = (0, 0);
                let mut contacts: BTreeMap<String, Vec<f64>> = BTreeMap::new();
                for k in 0..OBJECTS {
                    let s = scene(class, task, 1000 + k, OrientationBin::nearest(40.0 * k as f64), 1024, 30.0)?;
                    let nominal = *s.problem.approach().expect("benchmark scenes carry D");
                    let cone = if tilt > 0.0 { nominal.tilted_down(tilt)? } else { nominal };
                    let problem = s.problem.with_constraints(s.problem.allowed().to_vec(), Some(cone))?;
                    let report = plan(&problem, &params, &robot)?;
                    let Some(g) = report.outcome.grasp() else { continue };
                    found += 1;
                    if g.arm.reachable() {
                        reached += 1;
                        continue;
                    }
                    let scene = ArmScene::new(&robot.arm, &robot.workcell, problem.mesh(), g.arm.object_pose, &[])?;
                    let mut best: Option<(f64, String)> = None;
                    for ik in robot.arm.ik_solutions(&g.arm.palm_pose, &Default::default())? {
                        let c = scene.contact(&ik.joints, &g.joints, ArmPhase::Grasp, -params.collision_tolerance)?;
                        let (d, what) = c.map_or((0.0, "the pre-grasp".to_string()), |c| (c.distance, format!("{} ~ {}", c.link, c.with)));
                        if best.as_ref().is_none_or(|b| d > b.0) {
                            best = Some((d, what));
                        }
                    }
                    let (depth, what) = best.unwrap_or((f64::NAN, "no IK solution within the joint limits".to_string()));
                    contacts.entry(what).or_default().push(-depth * 1000.0);
                }
                let summary: Vec<String> = contacts
                    .iter()
                    .map(|(what, depths)| {
                        let mut d = depths.clone();
                        d.sort_by(f64::total_cmp);
                        let median = d[d.len() / 2];
                        if median.is_finite() {
                            format!("{what}: {} ({median:.0} mm)", d.len())
                        } else {
                            format!("{what}: {}", d.len())
                        }
                    })
                    .collect();
                let d = if tilt > 0.0 { format!("tilted {tilt}°") } else { "nominal".to_string() };
                println!("| {class} / {task} | {d} | {found}/{OBJECTS} | {reached}/{found} | {} |", summary.join("; "));
            }
        }
    }
    symmetric_band(&robot)
}

/// The band of elevations against a cone about the bin's azimuth, with the arm in the search.
fn symmetric_band(robot: &PlannerRobot) -> Result<(), Box<dyn std::error::Error>> {
    println!("\n| class | D a band of elevations | D a cone about the bin's azimuth |\n|---|---|---|");
    for class in ObjectClass::ALL.into_iter().filter(|c| c.is_rotationally_symmetric()) {
        let task = afforded_tasks(class)[0];
        let mut found = [0; 2];
        for instance in 1..3 {
            for bin in [0, 9, 18, 27] {
                let s = scene(class, task, instance, OrientationBin::new(bin)?, 512, 30.0)?;
                let band = *s.problem.approach().expect("benchmark scenes carry D");
                let cone = ApproachConstraint::from_direction(band.direction.into_inner(), band.tolerance_deg)?;
                for (k, d) in [band, cone].into_iter().enumerate() {
                    let problem = s.problem.with_constraints(s.problem.allowed().to_vec(), Some(d))?;
                    found[k] += usize::from(plan(&problem, &PlannerParams::default(), robot)?.outcome.grasp().is_some());
                }
            }
        }
        println!("| {class} | {}/8 | {}/8 |", found[0], found[1]);
    }
    Ok(())
}
