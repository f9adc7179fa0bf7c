//! Fuzzes the mask-to-surface step and the extraction after it on small volumes built from
//! the input, with the checks of `mask_volume.rs`.
#![no_main]

use libfuzzer_sys::fuzz_target;

mod mask_volume;

fuzz_target!(|data: &[u8]| mask_volume::check(data));
