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

/// One edit of a random sequence: strokes removed (indices into the scene before) and strokes
/// inserted (each at an index into the scene as the insertions before it left it), or strokes
/// replaced in place.
#[derive(Clone, Debug)]
enum Edit {
    Splice {
        removed: Vec<prop::sample::Index>,
        inserted: Vec<(prop::sample::Index, Stroke)>,
    },
    Replace(Vec<(prop::sample::Index, Stroke)>),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (
            prop::collection::vec(any::<prop::sample::Index>(), 0..4),
            prop::collection::vec((any::<prop::sample::Index>(), small_stroke()), 0..4),
        )
            .prop_map(|(removed, inserted)| Edit::Splice { removed, inserted }),
        prop::collection::vec((any::<prop::sample::Index>(), small_stroke()), 1..3)
            .prop_map(Edit::Replace),
    ]
}

proptest! {
    #![proptest_config(config(48))]

    /// Random sequences of added, removed and replaced strokes, followed by `splice` and
    /// `replace`, leave an index that finds what a scan of the edited scene finds, after every
    /// edit, and builds only the strokes the edit brought in.
    #[test]
    fn an_index_that_follows_adds_removes_and_replaces_returns_what_a_scan_returns(
        strokes in prop::collection::vec(small_stroke(), 0..30),
        edits in prop::collection::vec(edit(), 1..8),
        probes in prop::collection::vec((-20.0..420.0f64, -20.0..420.0f64), 48),
        bands in prop::collection::vec([-20.0..420.0f64, -20.0..420.0f64, 0.0..300.0f64, 0.0..300.0f64], 12),
    ) {
        let mut scene = scene(strokes);
        let mut index = HitIndex::new(&scene, GeometryOptions::tolerance(0.25));
        let mut fresh_ids = 0;
        for edit in edits {
            match edit {
                Edit::Splice { removed, inserted } => {
                    let len = scene.strokes.len();
                    let mut gone: Vec<usize> = if len == 0 { Vec::new() } else { removed.iter().map(|i| i.index(len)).collect() };
                    gone.sort_unstable();
                    gone.dedup();
                    for &i in gone.iter().rev() {
                        scene.strokes.remove(i);
                    }
                    let mut ids = Vec::new();
                    for (at, stroke) in inserted {
                        fresh_ids += 1;
                        let id = format!("new{fresh_ids}");
                        ids.push(id.clone());
                        scene.strokes.insert(at.index(scene.strokes.len() + 1), Stroke { id, ..stroke });
                    }
                    // The inserted strokes by their places in the scene after, ascending.
                    let places: Vec<(usize, Stroke)> = scene.strokes.iter().enumerate().filter(|(_, s)| ids.contains(&s.id)).map(|(i, s)| (i, s.clone())).collect();
                    // Removed in another order than the scene's: any order will do.
                    gone.reverse();
                    prop_assert_eq!(index.splice(&gone, places), Ok(ids.len()));
                }
                Edit::Replace(changes) => {
                    if scene.strokes.is_empty() {
                        continue;
                    }
                    let mut replaced = Vec::new();
                    for (at, stroke) in changes {
                        let i = at.index(scene.strokes.len());
                        let id = scene.strokes[i].id.clone();
                        scene.strokes[i] = Stroke { id, ..stroke };
                        replaced.push((i, scene.strokes[i].clone()));
                    }
                    prop_assert!(index.replace(&replaced) <= replaced.len());
                }
            }
            prop_assert_eq!(index.len(), scene.strokes.len());
            // The reference: a scan of every stroke of the edited scene.
            let scan = HitIndex::new(&scene, GeometryOptions::tolerance(0.25));
            let on_points: Vec<(f64, f64)> = scene.strokes.iter().flat_map(|s| s.points.iter().map(|p| (p.x, p.y))).collect();
            for &(x, y) in probes.iter().chain(&on_points) {
                let p = Point::new(x, y);
                prop_assert_eq!(index.strokes_at(p), scan.strokes_at_by_scan(p), "at {:?}", p);
            }
            for &[x0, y0, w, h] in &bands {
                let band = Rect::new(x0, y0, x0 + w, y0 + h);
                prop_assert_eq!(index.strokes_within(band), scan.strokes_within_by_scan(band), "in {:?}", band);
            }
            for i in 0..scene.strokes.len() {
                prop_assert_eq!(index.bounds(i), scan.bounds(i), "bounds of stroke {}", i);
            }
        }
    }
}

/// A splice with an index out of range, repeated or out of order is refused with what is wrong,
/// and the index answers as before.
#[test]
fn a_bad_splice_is_refused_and_changes_nothing() {
    let strokes: Vec<Stroke> = (0..3)
        .map(|i| Stroke {
            id: String::new(),
            degree: 3,
            color_mode: ColorMode::Linear,
            outline_mode: OutlineMode::Exact,
            caps: Caps::default(),
            points: (0..4)
                .map(|k| ControlPoint {
                    x: 50.0 + 40.0 * f64::from(k),
                    y: 60.0 + 100.0 * f64::from(i),
                    r: [8.0, 8.0],
                    color: [Color::BLACK; 2],
                    outer: [None; 2],
                })
                .collect(),
            parent: None,
            hidden: false,
            locked: false,
        })
        .collect();
    let scene = scene(strokes);
    let mut index = HitIndex::new(&scene, GeometryOptions::tolerance(0.25));
    let probe = Point::new(110.0, 160.0);
    assert_eq!(index.strokes_at(probe), [1]);
    let extra = scene.strokes[0].clone();
    let refusals = [
        (vec![3], vec![], "removed: stroke 3 is not among the 3 strokes indexed"),
        (vec![1, 1], vec![], "removed: stroke 1 is named twice"),
        (vec![], vec![(4, extra.clone())], "inserted: place 4 is not after the one before it, or not within the 4 strokes of the scene after the edit"),
        (vec![0], vec![(1, extra.clone()), (1, extra.clone())], "inserted: place 1 is not after the one before it, or not within the 4 strokes of the scene after the edit"),
    ];
    for (removed, inserted, message) in refusals {
        let error = index.splice(&removed, inserted).unwrap_err();
        assert_eq!(error.to_string(), message);
        assert_eq!(index.len(), 3);
        assert_eq!(index.strokes_at(probe), [1]);
    }
    // Removing the first stroke moves the hit to index 0.
    assert_eq!(index.splice(&[0], vec![]), Ok(0));
    assert_eq!(index.strokes_at(probe), [0]);
}
