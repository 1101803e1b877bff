//! Measures generation time per class (run with `--release`).
//!
//! `cargo run --release -p affgrasp-synth --example timing -- [objects_per_class]`

use affgrasp_core::ObjectClass;
use affgrasp_synth::generate;
use std::error::Error;
use std::time::Instant;

fn main() -> Result<(), Box<dyn Error>> {
    let per_class: u64 = std::env::args().nth(1).map(|a| a.parse()).transpose()?.unwrap_or(200);
    let mut total = 0.0;
    println!("{:<12} {:>10} {:>10} {:>10}", "class", "mean ms", "max ms", "faces");
    for class in ObjectClass::ALL {
        let (mut sum, mut max, mut faces) = (0.0f64, 0.0f64, 0usize);
        for seed in 0..per_class {
            let start = Instant::now();
            let o = generate(class, seed)?;
            let ms = start.elapsed().as_secs_f64() * 1e3;
            sum += ms;
            max = max.max(ms);
            faces += o.mesh.faces().len();
        }
        total += sum;
        println!("{:<12} {:>10.3} {:>10.3} {:>10}", class.name(), sum / per_class as f64, max, faces / per_class as usize);
    }
    println!("all classes: {:.3} ms per object on average", total / (per_class * ObjectClass::ALL.len() as u64) as f64);
    Ok(())
}
