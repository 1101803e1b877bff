//! Planning latency on two generated scenes with their true constraints.
//!
//! `cargo bench -p affgrasp-eval --bench planner`

use affgrasp_core::{ObjectClass, OrientationBin, Task};
use affgrasp_eval::scenes::scene;
use affgrasp_planner::{plan, PlannerParams, PlannerRobot};
use criterion::{criterion_main, Criterion};
use std::hint::black_box;

fn planner(c: &mut Criterion) {
    let robot = PlannerRobot::new().expect("bundled robot loads");
    let params = PlannerParams::default();
    let mut group = c.benchmark_group("plan");
    group.sample_size(10);
    for (class, task, bin) in [(ObjectClass::Knife, Task::Cut, 18), (ObjectClass::Can, Task::Pour, 5)] {
        let s = scene(class, task, 0, OrientationBin::new(bin).expect("valid bin"), 1024, 30.0).expect("scene builds");
        group.bench_function(format!("{}_{}", class.name(), task.name()), |b| {
            b.iter(|| black_box(plan(black_box(&s.problem), &params, &robot).expect("plans")))
        });
    }
    group.finish();
}

// `criterion_group!` defines an undocumented `pub fn`; in a private module it is no public item.
mod group {
    criterion::criterion_group!(benches, super::planner);
}
criterion_main!(group::benches);
