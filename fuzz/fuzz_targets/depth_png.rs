#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    affgrasp_fuzz::run("depth_png", data).expect("a known target");
});
