//! The strokes of a scene in drawing order, with their geometry built at the output's tolerance.

use crate::Viewport;
use xbsc::{GeometryOptions, Scene, Stroke, StrokeGeometry};

/// The order in which strokes are drawn: file order, except that a marking comes after its
/// parent (and after its parent's own parent, and so on). Strokes whose parent is missing, or
/// caught in a cycle (neither passes validation), keep their file position.
pub fn drawing_order(scene: &Scene) -> Vec<usize> {
    #[derive(Clone, Copy, PartialEq)]
    enum State {
        New,
        Visiting,
        Done,
    }
    let parent_of = scene.parent_indices();
    let mut state = vec![State::New; scene.strokes.len()];
    let mut order = Vec::with_capacity(scene.strokes.len());
    for start in 0..scene.strokes.len() {
        // Walk up the parent chain, then emit from the top down.
        let mut chain = Vec::new();
        let mut current = Some(start);
        while let Some(index) = current {
            if state[index] != State::New {
                break;
            }
            state[index] = State::Visiting;
            chain.push(index);
            current = parent_of[index];
        }
        for &index in chain.iter().rev() {
            state[index] = State::Done;
            order.push(index);
        }
    }
    order
}

/// The geometry options that give `tolerance_px` output pixels in `viewport`.
pub fn geometry_options(viewport: &Viewport, tolerance_px: f64) -> GeometryOptions {
    GeometryOptions::tolerance(viewport.canvas_tolerance(tolerance_px))
}

/// The strokes that are drawn, in drawing order: hidden strokes are not (their markings are,
/// unless hidden too: `docs/FORMAT.md`).
pub fn drawn_strokes(scene: &Scene) -> impl Iterator<Item = &Stroke> {
    drawn_indices(scene)
        .into_iter()
        .map(|index| &scene.strokes[index])
}

/// The indices in `scene.strokes` of [`drawn_strokes`], in drawing order.
pub fn drawn_indices(scene: &Scene) -> Vec<usize> {
    let mut order = drawing_order(scene);
    order.retain(|&index| !scene.strokes[index].hidden);
    order
}

/// Each stroke drawn ([`drawn_strokes`]) with its geometry.
pub fn stroke_layers<'a>(
    scene: &'a Scene,
    options: &GeometryOptions,
) -> Vec<(&'a Stroke, StrokeGeometry)> {
    drawn_strokes(scene)
        .map(|stroke| (stroke, StrokeGeometry::new(stroke, options)))
        .collect()
}

/// A stroke's painted region in canvas coordinates, as the polygons [`crate::compose`] fills.
pub fn region_polygons(geometry: &StrokeGeometry) -> Vec<Vec<[f64; 2]>> {
    geometry
        .region_contours()
        .into_iter()
        .map(|contour| contour.into_iter().map(|p| [p.x, p.y]).collect())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use xbsc::{Canvas, Caps, Color, ColorMode, ControlPoint, DiffusionExtent, OutlineMode};

    fn stroke(id: &str, parent: Option<&str>) -> Stroke {
        Stroke {
            id: id.into(),
            degree: 1,
            color_mode: ColorMode::Linear,
            outline_mode: OutlineMode::Exact,
            caps: Caps::default(),
            points: vec![
                ControlPoint {
                    x: 0.0,
                    y: 0.0,
                    r: [1.0; 2],
                    color: [Color::BLACK; 2],
                    outer: [None; 2]
                };
                2
            ],
            parent: parent.map(String::from),
            hidden: false,
            locked: false,
        }
    }

    fn scene(strokes: Vec<Stroke>) -> Scene {
        Scene {
            canvas: Canvas {
                width: 10.0,
                height: 10.0,
                background: Color::WHITE,
                diffusion: DiffusionExtent::Strokes,
            },
            strokes,
            animation: None,
        }
    }

    #[test]
    fn markings_follow_their_parents() {
        let s = scene(vec![
            stroke("eye", Some("face")),
            stroke("a", None),
            stroke("face", None),
            stroke("pupil", Some("eye")),
        ]);
        assert_eq!(drawing_order(&s), vec![2, 0, 1, 3]);
    }

    #[test]
    fn hidden_strokes_are_not_drawn_and_their_markings_are() {
        let mut s = scene(vec![stroke("face", None), stroke("eye", Some("face"))]);
        s.strokes[0].hidden = true;
        let options = GeometryOptions::tolerance(0.25);
        let ids: Vec<&str> = stroke_layers(&s, &options)
            .iter()
            .map(|(stroke, _)| stroke.id.as_str())
            .collect();
        assert_eq!(ids, ["eye"]);
    }

    #[test]
    fn file_order_is_kept_otherwise() {
        let s = scene(vec![
            stroke("a", None),
            stroke("b", None),
            stroke("c", Some("a")),
        ]);
        assert_eq!(drawing_order(&s), vec![0, 1, 2]);
    }

    #[test]
    fn cycles_and_missing_parents_do_not_hang() {
        let s = scene(vec![
            stroke("a", Some("b")),
            stroke("b", Some("a")),
            stroke("c", Some("nobody")),
        ]);
        let mut order = drawing_order(&s);
        order.sort();
        assert_eq!(order, vec![0, 1, 2]);
    }
}
