//! The scene reader on any bytes: never a panic; what it accepts validates and round-trips.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match xbsc::Scene::from_json_str(text) {
        Ok(scene) => {
            assert!(scene.validate().is_ok());
            let written = scene.to_json_string();
            let again = xbsc::Scene::from_json_str(&written).expect("a written scene reads back");
            assert_eq!(again, scene);
        }
        Err(errors) => {
            assert!(!errors.errors().is_empty());
            let _ = errors.to_string();
        }
    }
});
