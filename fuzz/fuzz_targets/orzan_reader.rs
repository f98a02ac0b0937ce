//! The diffusion-curve XML reader (Orzan et al.) on any text, and the constraints it draws.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(curves) = xbsc_render::orzan::parse(text) {
        // A small raster keeps each run fast; the constraint drawing is what is exercised.
        let _ = curves.constraints(64);
    }
});
