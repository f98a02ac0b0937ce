//! The constraint image reader of `xbsc diffuse`: PNG decoding, the fixed pixels, and for a
//! small image the solve.
#![no_main]

use libfuzzer_sys::fuzz_target;
use xbsc_diffuse::{solve, Constraints, SolveOptions};
use xbsc_render::Image;

fuzz_target!(|data: &[u8]| {
    let Ok(image) = Image::decode_png(data) else {
        return;
    };
    let (width, height) = (image.width(), image.height());
    assert_eq!(image.pixels().len(), width as usize * height as usize * 4);
    let Ok(constraints) = Constraints::from_rgba8(width, height, image.pixels()) else {
        return;
    };
    if constraints.fixed_count() > 0 && width as usize * height as usize <= 4096 {
        let solution = solve(&constraints, &SolveOptions::DEFAULT, None).expect("a solve");
        assert!(solution.values.iter().all(|v| v.is_finite()));
    }
});
