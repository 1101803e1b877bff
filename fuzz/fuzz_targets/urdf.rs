#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    affgrasp_fuzz::run("urdf", data).expect("a known target");
});
