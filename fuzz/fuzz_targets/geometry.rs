//! The geometry of any scene the reader accepts: outline, mesh and both areas.
#![no_main]

use libfuzzer_sys::fuzz_target;
use xbsc_fuzz::{check_geometry, FuzzScene};

fuzz_target!(|scene: FuzzScene| {
    check_geometry(&scene.0);
});
