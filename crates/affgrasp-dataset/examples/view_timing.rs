//! Time to make a sample of each view (a training batch's cost), N samples spread over the train
//! split: `cargo run --release -p affgrasp-dataset --example view_timing -- 60`
use affgrasp_dataset::{dataset_specs, make_sample, scan_view_specs, DatasetPlan, SampleParams, ScanView, Split};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: usize = std::env::args().nth(1).map_or(Ok(60), |a| a.parse())?;
    let plan = DatasetPlan { objects_per_class: 1000, split: Split::Train, partial: true, epoch: 0 };
    let params = SampleParams::default();
    let full = dataset_specs(&DatasetPlan { partial: false, ..plan });
    let views = [
        ("full", full),
        ("sphere partial", dataset_specs(&plan)),
        ("table top", scan_view_specs(&plan, ScanView::TableTop)),
        ("scan-like", scan_view_specs(&plan, ScanView::Scan)),
    ];
    for (name, specs) in views {
        let step = specs.len() / n;
        let started = Instant::now();
        let mut points = 0;
        for s in specs.iter().step_by(step).take(n) {
            points += make_sample(s, &params)?.points.len();
        }
        let ms = started.elapsed().as_secs_f64() * 1e3 / n as f64;
        println!("{name}: {ms:.1} ms per sample, {} points on average", points / n);
    }
    Ok(())
}
