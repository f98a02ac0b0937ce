//! Squash and stretch of accepted scenes, exact and by annealing (few iterations): never a
//! panic; a success keeps a valid scene whose geometry holds.
#![no_main]

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use xbsc::deform::{
    deform_scene, AnnealOptions, Axis, DeformOptions, Method, SceneConstraints, Selection, Squash,
};
use xbsc_fuzz::{check_geometry, FuzzScene};

/// The scene comes last: it takes what the data has left, and the options before it then see
/// real bytes (first, they were always zero: the scene had used up the input).
#[derive(Debug, Arbitrary)]
struct Input {
    /// The factor in hundredths.
    factor: u16,
    horizontal: bool,
    anneal: bool,
    iterations: u8,
    seed: u64,
    lock_first_radius: bool,
    scene: FuzzScene,
}

fuzz_target!(|input: Input| {
    let scene = &input.scene.0;
    let factor = (f64::from(input.factor) / 100.0).max(0.01);
    let mut squash = Squash::new(factor);
    if input.horizontal {
        squash = squash.with_axis(Axis::X);
    }
    let mut options = DeformOptions::default();
    if input.anneal {
        options.method = Method::Anneal(
            AnnealOptions::default()
                .with_iterations(1 + usize::from(input.iterations % 40))
                .with_seed(input.seed),
        );
    }
    let mut constraints = SceneConstraints::default();
    if input.lock_first_radius {
        constraints.lock_radius(&scene.strokes[0].id, 0, xbsc::Side::One);
    }
    if let Ok(deformed) = deform_scene(scene, &Selection::All, &constraints, &squash, &options) {
        assert!(deformed.scene.validate().is_ok(), "{:?}", deformed.scene);
        check_geometry(&deformed.scene);
    }
});
