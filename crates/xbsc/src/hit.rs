//! Which strokes are where: an R-tree ([`rstar`]) over the bounding boxes of the strokes'
//! painted regions, so that a click or a rubber band examines only the strokes whose boxes it
//! meets, not every stroke of the scene. The editor keeps one index and updates it after each
//! edit; an update rebuilds the geometry of the changed strokes only.
//!
//! A point is inside a stroke when the non-zero winding number of the stroke's painted region
//! ([`StrokeGeometry::region_path`]: outer boundaries +1, holes −1) about it is not zero. Hidden
//! strokes are not drawn, so they are not indexed.

use std::cell::OnceCell;
use std::collections::HashMap;

use kurbo::{BezPath, Point, Rect, Shape};
use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{RTree, AABB};

use crate::{GeometryOptions, Scene, Stroke, StrokeGeometry};

type Boxed = GeomWithData<Rectangle<[f64; 2]>, usize>;

/// One stroke, the bounding box of its painted region (`None`: nothing painted, or hidden) and
/// the region itself, built on the first query that needs it: the region is a boolean union of
/// the mesh's triangles and costs as much again as the geometry, while a point query reaches the
/// regions of only the few strokes whose boxes hold the point. The box is the mesh's: a union
/// of triangles has the bounding box of its triangles.
#[derive(Clone)]
struct Entry {
    stroke: Stroke,
    bounds: Option<Rect>,
    region: OnceCell<BezPath>,
}

impl Entry {
    fn new(stroke: &Stroke, options: &GeometryOptions) -> Entry {
        let bounds = if stroke.hidden {
            None
        } else {
            StrokeGeometry::new(stroke, options).mesh_bounds()
        };
        Entry {
            stroke: stroke.clone(),
            bounds: bounds.filter(|b| b.is_finite()),
            region: OnceCell::new(),
        }
    }

    fn holds(&self, p: Point, options: &GeometryOptions) -> bool {
        self.bounds.is_some_and(|b| b.contains(p))
            && self
                .region
                .get_or_init(|| StrokeGeometry::new(&self.stroke, options).region_path())
                .winding(p)
                != 0
    }
}

/// The painted regions of a scene's strokes behind an R-tree of their bounding boxes. Strokes
/// are named by their index in the scene given last.
pub struct HitIndex {
    options: GeometryOptions,
    entries: Vec<Entry>,
    tree: RTree<Boxed>,
}

impl HitIndex {
    /// The index of every stroke of `scene`, regions within `options.tolerance`.
    pub fn new(scene: &Scene, options: GeometryOptions) -> HitIndex {
        let mut index = HitIndex {
            options,
            entries: Vec::new(),
            tree: RTree::new(),
        };
        index.update(scene);
        index
    }

    /// Follow `scene`: a stroke equal to one already indexed (same id, same content) keeps its
    /// region, the others are built afresh. Returns how many strokes were built.
    pub fn update(&mut self, scene: &Scene) -> usize {
        let mut old: HashMap<String, Entry> = self
            .entries
            .drain(..)
            .map(|entry| (entry.stroke.id.clone(), entry))
            .collect();
        let mut built = 0;
        self.entries = scene
            .strokes
            .iter()
            .map(|stroke| match old.remove(&stroke.id) {
                Some(entry) if entry.stroke == *stroke => entry,
                _ => {
                    built += 1;
                    Entry::new(stroke, &self.options)
                }
            })
            .collect();
        self.rebuild_tree();
        built
    }

    /// Put each `(index, stroke)` in place of the stroke at that index (an edit that replaced
    /// some strokes and kept the others and their order), building only those. Indices out of
    /// range are left out; returns how many strokes were built.
    pub fn replace(&mut self, changes: &[(usize, Stroke)]) -> usize {
        let mut built = 0;
        for (i, stroke) in changes {
            if let Some(entry) = self.entries.get_mut(*i) {
                if entry.stroke != *stroke {
                    *entry = Entry::new(stroke, &self.options);
                    built += 1;
                }
            }
        }
        self.rebuild_tree();
        built
    }

    fn rebuild_tree(&mut self) {
        // Bulk loading is O(n log n) and gives a better tree than n insertions.
        self.tree = RTree::bulk_load(
            self.entries
                .iter()
                .enumerate()
                .filter_map(|(i, entry)| {
                    let b = entry.bounds?;
                    Some(Boxed::new(
                        Rectangle::from_corners([b.x0, b.y0], [b.x1, b.y1]),
                        i,
                    ))
                })
                .collect(),
        );
    }

    /// How many strokes the scene had.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether the scene had no strokes.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The bounding box of stroke `index`'s painted region; `None` when it paints nothing, is
    /// hidden or out of range.
    pub fn bounds(&self, index: usize) -> Option<Rect> {
        self.entries.get(index)?.bounds
    }

    /// The strokes whose painted region holds `p`, in scene order.
    pub fn strokes_at(&self, p: Point) -> Vec<usize> {
        let mut hits: Vec<usize> = self
            .tree
            .locate_all_at_point(&[p.x, p.y])
            .map(|boxed| boxed.data)
            .filter(|&i| self.entries[i].holds(p, &self.options))
            .collect();
        hits.sort_unstable();
        hits
    }

    /// The strokes whose painted bounding box lies wholly inside `band` (the rubber band), in
    /// scene order.
    pub fn strokes_within(&self, band: Rect) -> Vec<usize> {
        let envelope = AABB::from_corners([band.x0, band.y0], [band.x1, band.y1]);
        let mut hits: Vec<usize> = self
            .tree
            .locate_in_envelope(&envelope)
            .map(|boxed| boxed.data)
            .collect();
        hits.sort_unstable();
        hits
    }

    /// [`HitIndex::strokes_at`] by looking at every stroke: the reference the tests hold the
    /// index to.
    pub fn strokes_at_by_scan(&self, p: Point) -> Vec<usize> {
        (0..self.entries.len())
            .filter(|&i| self.entries[i].holds(p, &self.options))
            .collect()
    }

    /// [`HitIndex::strokes_within`] by looking at every stroke.
    pub fn strokes_within_by_scan(&self, band: Rect) -> Vec<usize> {
        (0..self.entries.len())
            .filter(|&i| {
                self.entries[i].bounds.is_some_and(|b| {
                    b.x0 >= band.x0 && b.x1 <= band.x1 && b.y0 >= band.y0 && b.y1 <= band.y1
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{point, stroke};

    fn straight(id: &str, y: f64, r: f64) -> Stroke {
        let mut s = stroke(
            (0..4)
                .map(|i| point(100.0 + 100.0 * f64::from(i), y, [r, r]))
                .collect(),
            3,
        );
        s.id = id.to_owned();
        s
    }

    fn scene(strokes: Vec<Stroke>) -> Scene {
        Scene {
            canvas: crate::Canvas {
                width: 700.0,
                height: 400.0,
                background: crate::Color::WHITE,
                diffusion: crate::DiffusionExtent::Strokes,
            },
            strokes,
            animation: None,
        }
    }

    #[test]
    fn overlapping_strokes_are_all_hit_and_hidden_ones_never() {
        let mut s = scene(vec![
            straight("wide", 200.0, 30.0),
            straight("thin", 205.0, 10.0),
            straight("far", 350.0, 10.0),
        ]);
        let index = HitIndex::new(&s, GeometryOptions::DEFAULT);
        assert_eq!(index.strokes_at(Point::new(250.0, 205.0)), [0, 1]);
        assert_eq!(index.strokes_at(Point::new(250.0, 225.0)), [0]);
        assert_eq!(
            index.strokes_at(Point::new(250.0, 300.0)),
            Vec::<usize>::new()
        );
        let band = Rect::new(50.0, 150.0, 600.0, 260.0);
        assert_eq!(index.strokes_within(band), [0, 1]);
        s.strokes[1].hidden = true;
        let index = HitIndex::new(&s, GeometryOptions::DEFAULT);
        assert_eq!(index.strokes_at(Point::new(250.0, 205.0)), [0]);
        assert_eq!(index.bounds(1), None);
    }

    /// The index boxes strokes by their mesh's triangles without building the painted region;
    /// the region's own box must be the same, for a straight stroke and for one that folds
    /// (radii far larger than its bends, where the union removes most of the triangles' edges).
    #[test]
    fn the_mesh_box_is_the_painted_regions_box() {
        let mut folded = stroke(
            vec![
                point(300.0, 200.0, [80.0, 5.0]),
                point(320.0, 260.0, [120.0, 90.0]),
                point(290.0, 230.0, [60.0, 150.0]),
                point(340.0, 190.0, [5.0, 70.0]),
            ],
            3,
        );
        folded.id = "folded".to_owned();
        for s in [straight("straight", 200.0, 30.0), folded] {
            let geometry = StrokeGeometry::new(&s, &GeometryOptions::DEFAULT);
            let mesh = geometry.mesh_bounds().expect("a stroke with an area");
            let region = geometry.region_path().bounding_box();
            for (a, b) in [
                (mesh.x0, region.x0),
                (mesh.y0, region.y0),
                (mesh.x1, region.x1),
                (mesh.y1, region.y1),
            ] {
                assert!(
                    (a - b).abs() < 1e-6,
                    "{}: mesh {mesh:?}, region {region:?}",
                    s.id
                );
            }
        }
    }

    #[test]
    fn an_update_rebuilds_only_the_changed_strokes() {
        let mut s = scene(vec![
            straight("a", 100.0, 10.0),
            straight("b", 200.0, 10.0),
            straight("c", 300.0, 10.0),
        ]);
        let mut index = HitIndex::new(&s, GeometryOptions::DEFAULT);
        s.strokes[1].points[0].y += 50.0;
        s.strokes.swap(0, 2);
        assert_eq!(index.update(&s), 1);
        // Scene order now: c, b (moved), a.
        assert_eq!(index.strokes_at(Point::new(200.0, 300.0)), [0]);
        assert_eq!(index.strokes_at(Point::new(200.0, 100.0)), [2]);
        assert_eq!(
            index.strokes_at(Point::new(400.0, 200.0)),
            index.strokes_at_by_scan(Point::new(400.0, 200.0))
        );
    }
}
