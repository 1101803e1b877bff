//! Prints `affgrasp_detect::WINDOW_LABEL_FREQUENCIES` as measured on the generator: the label
//! shares of the training windows of each class (instances `0..N` of the training split, full and
//! partial views; N defaults to the constant's).
//!
//! `cargo run --release -p affgrasp-dataset --example window_label_frequencies [-- N]`

use affgrasp_core::ObjectClass;
use affgrasp_dataset::{window_label_frequencies, SampleParams};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n = match std::env::args().nth(1) {
        Some(a) => a.parse()?,
        None => affgrasp_detect::WINDOW_LABEL_INSTANCES,
    };
    let table = window_label_frequencies(n, &SampleParams::default())?;
    println!("// cut, poke, pound, pour, support, none");
    for (class, row) in ObjectClass::ALL.iter().zip(table) {
        let cells: Vec<String> = row.iter().map(|f| format!("{f:.4}")).collect();
        println!("[{}], // {}", cells.join(", "), class.name());
    }
    Ok(())
}
