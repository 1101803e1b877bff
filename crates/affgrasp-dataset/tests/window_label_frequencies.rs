//! The window label shares that the class prior ships are those the generator gives today.

use affgrasp_dataset::{window_label_frequencies, SampleParams};
use affgrasp_detect::{WINDOW_LABEL_FREQUENCIES, WINDOW_LABEL_INSTANCES};

#[test]
fn the_shipped_window_label_shares_are_measured_on_the_generator() {
    let measured = window_label_frequencies(WINDOW_LABEL_INSTANCES, &SampleParams::default()).unwrap();
    for (c, (got, shipped)) in measured.iter().zip(&WINDOW_LABEL_FREQUENCIES).enumerate() {
        for (o, (g, s)) in got.iter().zip(shipped).enumerate() {
            assert!(
                (g - f64::from(*s)).abs() < 1e-4,
                "class {c}, output {o}: measured {g:.4}, shipped {s}; rerun \
                 `cargo run --release -p affgrasp-dataset --example window_label_frequencies` and update the table"
            );
        }
    }
}
