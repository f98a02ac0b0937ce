//! The SVG reader (the scene `xbsc export` embeds) on any text.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(scene) = xbsc_render::scene_from_svg(text) {
        assert!(scene.validate().is_ok());
    }
});
