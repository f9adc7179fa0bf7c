//! Fuzzes the NIfTI reader with the checks of `volume_checks.rs`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use lumen_volume::VolumeFormat;

mod volume_checks;

fuzz_target!(|data: &[u8]| {
    volume_checks::check(data, VolumeFormat::Nifti, volume_checks::nifti_bound(data));
});
