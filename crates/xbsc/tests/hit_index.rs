//! The stroke index (`HitIndex`) finds exactly what a scan of every stroke finds: the strokes
//! under a point and the strokes inside a rubber band, on seeded random scenes, before and after
//! an update that changes some strokes.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use xbsc::kurbo::{Point, Rect};
use xbsc::{
    Canvas, Caps, Color, ColorMode, ControlPoint, DiffusionExtent, GeometryOptions, HitIndex,
    OutlineMode, Scene, Stroke,
};

fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(0x1d_e8),
        failure_persistence: None,
        ..Config::default()
    }
}

prop_compose! {
    /// A cubic stroke of 4 to 6 points near (cx, cy), radii 0 to 15, hidden one time in eight.
    fn small_stroke()(
        cx in 0.0..400.0f64,
        cy in 0.0..400.0f64,
        offsets in prop::collection::vec(([-40.0..40.0f64, -40.0..40.0f64], [0.0..15.0f64, 0.0..15.0f64]), 4..7),
        hidden in prop::bool::weighted(0.125),
    ) -> Stroke {
        Stroke {
            id: String::new(),
            degree: 3,
            color_mode: ColorMode::Linear,
            outline_mode: OutlineMode::Exact,
            caps: Caps::default(),
            points: offsets
                .into_iter()
                .map(|([dx, dy], r)| ControlPoint {
                    x: cx + dx,
                    y: cy + dy,
                    r,
                    color: [Color::BLACK; 2],
                    outer: [None; 2],
                })
                .collect(),
            parent: None,
            hidden,
            locked: false,
        }
    }
}

fn scene(strokes: Vec<Stroke>) -> Scene {
    let strokes = strokes
        .into_iter()
        .enumerate()
        .map(|(i, s)| Stroke {
            id: format!("s{i}"),
            ..s
        })
        .collect();
    Scene {
        canvas: Canvas {
            width: 400.0,
            height: 400.0,
            background: Color::WHITE,
            diffusion: DiffusionExtent::Strokes,
        },
        strokes,
        animation: None,
    }
}

fn same_hits(
    index: &HitIndex,
    probes: &[(f64, f64)],
    bands: &[[f64; 4]],
) -> Result<(), TestCaseError> {
    for &(x, y) in probes {
        let p = Point::new(x, y);
        prop_assert_eq!(
            index.strokes_at(p),
            index.strokes_at_by_scan(p),
            "at {:?}",
            p
        );
    }
    for &[x0, y0, w, h] in bands {
        let band = Rect::new(x0, y0, x0 + w, y0 + h);
        prop_assert_eq!(
            index.strokes_within(band),
            index.strokes_within_by_scan(band),
            "in {:?}",
            band
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(48))]

    #[test]
    fn the_index_returns_what_a_scan_returns(
        strokes in prop::collection::vec(small_stroke(), 1..40),
        replacements in prop::collection::vec((any::<prop::sample::Index>(), small_stroke()), 0..6),
        probes in prop::collection::vec((-20.0..420.0f64, -20.0..420.0f64), 64),
        bands in prop::collection::vec([-20.0..420.0f64, -20.0..420.0f64, 0.0..300.0f64, 0.0..300.0f64], 16),
    ) {
        let mut scene = scene(strokes);
        let mut index = HitIndex::new(&scene, GeometryOptions::tolerance(0.25));
        same_hits(&index, &probes, &bands)?;
        // Probes at the strokes' own control points land inside most strokes: real hits.
        let on_points: Vec<(f64, f64)> = scene.strokes.iter().flat_map(|s| s.points.iter().map(|p| (p.x, p.y))).collect();
        same_hits(&index, &on_points, &[])?;
        prop_assert!(on_points.iter().any(|&(x, y)| !index.strokes_at(Point::new(x, y)).is_empty()));

        let before = scene.clone();
        let mut changed = std::collections::BTreeSet::new();
        for (at, replacement) in replacements {
            let i = at.index(scene.strokes.len());
            let id = scene.strokes[i].id.clone();
            scene.strokes[i] = Stroke { id, ..replacement };
            changed.insert(i);
        }
        let mut replaced = HitIndex::new(&before, GeometryOptions::tolerance(0.25));
        let built = index.update(&scene);
        prop_assert!(built <= changed.len());
        same_hits(&index, &probes, &bands)?;
        // Replacing just the changed strokes gives the same index as the update.
        let changes: Vec<(usize, Stroke)> = changed.iter().map(|&i| (i, scene.strokes[i].clone())).collect();
        prop_assert!(replaced.replace(&changes) <= changed.len());
        same_hits(&replaced, &probes, &bands)?;
        // After the update the index answers as a fresh one does.
        let fresh = HitIndex::new(&scene, GeometryOptions::tolerance(0.25));
        for &(x, y) in &probes {
            let p = Point::new(x, y);
            prop_assert_eq!(index.strokes_at(p), fresh.strokes_at(p));
            prop_assert_eq!(replaced.strokes_at(p), fresh.strokes_at(p));
        }
        for &[x0, y0, w, h] in &bands {
            let band = Rect::new(x0, y0, x0 + w, y0 + h);
            prop_assert_eq!(replaced.strokes_within(band), fresh.strokes_within(band));
        }
    }
}
