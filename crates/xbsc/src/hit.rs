//! Which strokes are where: an R-tree ([`rstar`]) over boxes that surely hold the strokes'
//! painted regions ([`reach`], from the control points alone), so that a click or a rubber band
//! examines only the strokes whose boxes it meets, not every stroke of the scene. The editor
//! keeps one index and updates it after each edit. No geometry is built until a query reaches a
//! stroke: then its painted region and that region's exact bounding box, once.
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

/// One stroke, a box its painted region surely lies in ([`reach`], from the control points
/// alone), and its painted region with the region's exact bounding box (the mesh's: a union of
/// triangles has the bounding box of its triangles), built on the first query that needs them:
/// the geometry costs a scene of ten thousand strokes a few hundred milliseconds, while a point
/// query reaches the regions of only the few strokes whose boxes hold the point.
#[derive(Clone)]
struct Entry {
    stroke: Stroke,
    reach: Option<Rect>,
    exact: OnceCell<(Option<Rect>, BezPath)>,
}

impl Entry {
    fn new(stroke: &Stroke) -> Entry {
        Entry {
            stroke: stroke.clone(),
            reach: reach(stroke),
            exact: OnceCell::new(),
        }
    }

    fn exact(&self, options: &GeometryOptions) -> &(Option<Rect>, BezPath) {
        self.exact.get_or_init(|| {
            let geometry = StrokeGeometry::new(&self.stroke, options);
            let bounds = geometry.mesh_bounds().filter(|b| b.is_finite());
            (bounds, geometry.region_path())
        })
    }

    /// The exact bounding box of the painted region (`None`: nothing painted, or hidden).
    fn bounds(&self, options: &GeometryOptions) -> Option<Rect> {
        self.reach?;
        self.exact(options).0
    }

    fn holds(&self, p: Point, options: &GeometryOptions) -> bool {
        self.reach.is_some_and(|b| b.contains(p))
            && self.bounds(options).is_some_and(|b| b.contains(p))
            && self.exact(options).1.winding(p) != 0
    }
}

/// A box, in canvas units, that holds everything `stroke` can paint, from its control points,
/// radii and caps alone (no geometry); `None` for a hidden stroke or one without points. The
/// skeleton lies in the convex hull of the control points and its radius is a convex blend of
/// theirs (both B-splines on the same basis); every outline point (an envelope, a round or
/// flat cap, a joint, a dot) lies at that radius from a skeleton point; a pointed cap's tip
/// lies `length` end radii beyond the end; a custom cap is a clamped B-spline in its control
/// points' hull, each `hypot(u, v)` end radii from the end at most. So the hull grown by the
/// largest radius times the largest of those factors holds the outline, and the painted region
/// (a union of mesh triangles between the skeleton and the outline) with it.
pub fn reach(stroke: &Stroke) -> Option<Rect> {
    use crate::Cap;
    if stroke.hidden || stroke.points.is_empty() {
        return None;
    }
    let radius = stroke.points.iter().flat_map(|p| p.r).fold(0.0, f64::max);
    let extent = |cap: &Cap| match cap {
        Cap::Round | Cap::Flat => 1.0,
        Cap::Point { length } => 1.0 + length.abs(),
        Cap::Custom { points } => points.iter().map(|[u, v]| u.hypot(*v)).fold(1.0, f64::max),
    };
    let grow = radius * extent(&stroke.caps.start).max(extent(&stroke.caps.end));
    let hull = stroke.points.iter().fold(
        Rect::new(
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ),
        |b, p| Rect::new(b.x0.min(p.x), b.y0.min(p.y), b.x1.max(p.x), b.y1.max(p.y)),
    );
    let out = hull.inflate(grow, grow);
    out.is_finite().then_some(out)
}

/// The painted regions of a scene's strokes behind an R-tree of their bounding boxes. Strokes
/// are named by their index in the scene given last.
///
/// Each stroke's entry lives in a slot that it keeps while it is in the scene; the tree holds
/// slots, so that an edit that adds, removes or replaces a few strokes ([`HitIndex::splice`],
/// [`HitIndex::replace`]) takes their entries out of the tree and puts the new ones in, at a
/// cost of the few strokes' geometry and `O(log n)` each in the tree, with the scene's order
/// (a slot a stroke, `O(n)` word moves) written afresh.
pub struct HitIndex {
    options: GeometryOptions,
    /// The strokes' entries by slot; a freed slot is `None` until a new stroke takes it.
    slots: Vec<Option<Entry>>,
    free: Vec<usize>,
    /// The slots in scene order.
    order: Vec<usize>,
    /// Each occupied slot's index in the scene.
    position: Vec<usize>,
    tree: RTree<Boxed>,
}

/// Why [`HitIndex::splice`] refused an edit (and changed nothing).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SpliceError {
    /// `removed` names index `index`, which the scene of `len` strokes does not have.
    RemovedOutOfRange { index: usize, len: usize },
    /// `removed` names index `index` twice.
    RemovedTwice { index: usize },
    /// `inserted` puts a stroke at `index`, which is not beyond the one before it or not within
    /// the scene after the edit, of `len` strokes.
    InsertedOutOfOrder { index: usize, len: usize },
}

impl std::fmt::Display for SpliceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SpliceError::RemovedOutOfRange { index, len } => {
                write!(f, "removed: stroke {index} is not among the {len} strokes indexed")
            }
            SpliceError::RemovedTwice { index } => write!(f, "removed: stroke {index} is named twice"),
            SpliceError::InsertedOutOfOrder { index, len } => write!(
                f,
                "inserted: place {index} is not after the one before it, or not within the {len} strokes of the scene after the edit"
            ),
        }
    }
}

impl std::error::Error for SpliceError {}

/// The tree's record of `entry` in `slot`: none for a stroke without a reach (hidden, no points).
fn boxed(entry: &Entry, slot: usize) -> Option<Boxed> {
    let b = entry.reach?;
    Some(Boxed::new(
        Rectangle::from_corners([b.x0, b.y0], [b.x1, b.y1]),
        slot,
    ))
}

impl HitIndex {
    /// The index of every stroke of `scene`, regions within `options.tolerance`.
    pub fn new(scene: &Scene, options: GeometryOptions) -> HitIndex {
        let mut index = HitIndex {
            options,
            slots: Vec::new(),
            free: Vec::new(),
            order: Vec::new(),
            position: Vec::new(),
            tree: RTree::new(),
        };
        index.update(scene);
        index
    }

    /// Follow `scene`: a stroke equal to one already indexed (same id, same content) keeps its
    /// region, the others are built afresh. Returns how many strokes were built.
    pub fn update(&mut self, scene: &Scene) -> usize {
        let mut old: HashMap<String, Entry> = self
            .slots
            .drain(..)
            .flatten()
            .map(|entry| (entry.stroke.id.clone(), entry))
            .collect();
        let mut built = 0;
        self.slots = scene
            .strokes
            .iter()
            .map(|stroke| {
                Some(match old.remove(&stroke.id) {
                    Some(entry) if entry.stroke == *stroke => entry,
                    _ => {
                        built += 1;
                        Entry::new(stroke)
                    }
                })
            })
            .collect();
        self.free.clear();
        self.order = (0..self.slots.len()).collect();
        self.position = self.order.clone();
        // Bulk loading is O(n log n) and gives a better tree than n insertions.
        self.tree = RTree::bulk_load(
            self.slots
                .iter()
                .enumerate()
                .filter_map(|(slot, entry)| boxed(entry.as_ref()?, slot))
                .collect(),
        );
        built
    }

    /// Put each `(index, stroke)` in place of the stroke at that index (an edit that replaced
    /// some strokes and kept the others and their order), building only those. Indices out of
    /// range are left out; returns how many strokes were built.
    pub fn replace(&mut self, changes: &[(usize, Stroke)]) -> usize {
        let mut built = 0;
        for (i, stroke) in changes {
            let Some(&slot) = self.order.get(*i) else {
                continue;
            };
            if self.slots[slot]
                .as_ref()
                .is_some_and(|entry| entry.stroke == *stroke)
            {
                continue;
            }
            self.vacate(slot);
            self.occupy(slot, Entry::new(stroke));
            built += 1;
        }
        built
    }

    /// Follow an edit that removed the strokes at the indices `removed` (in the scene before,
    /// in any order) and put each stroke of `inserted` at its index in the scene after (the
    /// indices ascending), the others kept in their order: a stroke drawn, strokes deleted or
    /// pasted, an undo of those. Builds only the inserted strokes; returns how many. Refuses an
    /// index out of range, repeated or out of order, before changing anything.
    pub fn splice(
        &mut self,
        removed: &[usize],
        inserted: Vec<(usize, Stroke)>,
    ) -> Result<usize, SpliceError> {
        let len = self.order.len();
        let mut gone = vec![false; len];
        for &index in removed {
            match gone.get_mut(index) {
                None => return Err(SpliceError::RemovedOutOfRange { index, len }),
                Some(true) => return Err(SpliceError::RemovedTwice { index }),
                Some(flag) => *flag = true,
            }
        }
        let after = len - removed.len() + inserted.len();
        let mut last = None;
        for &(index, _) in &inserted {
            if index >= after || last.is_some_and(|l| index <= l) {
                return Err(SpliceError::InsertedOutOfOrder { index, len: after });
            }
            last = Some(index);
        }
        for &index in removed {
            let slot = self.order[index];
            self.vacate(slot);
            self.slots[slot] = None;
            self.free.push(slot);
        }
        let before = std::mem::take(&mut self.order);
        let mut kept = before
            .iter()
            .zip(&gone)
            .filter(|&(_, &gone)| !gone)
            .map(|(&slot, _)| slot);
        let mut inserted = inserted.into_iter().peekable();
        let mut order = Vec::with_capacity(after);
        let built = inserted.len();
        for place in 0..after {
            let slot = match inserted.next_if(|(index, _)| *index == place) {
                Some((_, stroke)) => {
                    let slot = self.free.pop().unwrap_or_else(|| {
                        self.slots.push(None);
                        self.position.push(0);
                        self.slots.len() - 1
                    });
                    self.occupy(slot, Entry::new(&stroke));
                    slot
                }
                // The checks above leave as many kept strokes as places without an insertion.
                None => kept.next().expect("a kept stroke for each other place"),
            };
            self.position[slot] = place;
            order.push(slot);
        }
        self.order = order;
        Ok(built)
    }

    /// Takes the entry in `slot` out of the tree (the slot keeps it).
    fn vacate(&mut self, slot: usize) {
        if let Some(b) = self.slots[slot].as_ref().and_then(|e| boxed(e, slot)) {
            self.tree.remove(&b);
        }
    }

    /// Puts `entry` in `slot` and into the tree.
    fn occupy(&mut self, slot: usize, entry: Entry) {
        if let Some(b) = boxed(&entry, slot) {
            self.tree.insert(b);
        }
        self.slots[slot] = Some(entry);
    }

    fn entry(&self, slot: usize) -> &Entry {
        self.slots[slot]
            .as_ref()
            .expect("the tree and the order hold occupied slots only")
    }

    /// How many strokes the scene had.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// Whether the scene had no strokes.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }

    /// The bounding box of stroke `index`'s painted region; `None` when it paints nothing, is
    /// hidden or out of range.
    pub fn bounds(&self, index: usize) -> Option<Rect> {
        self.entry(*self.order.get(index)?).bounds(&self.options)
    }

    /// The strokes whose painted region holds `p`, in scene order.
    pub fn strokes_at(&self, p: Point) -> Vec<usize> {
        let mut hits: Vec<usize> = self
            .tree
            .locate_all_at_point(&[p.x, p.y])
            .map(|boxed| boxed.data)
            .filter(|&slot| self.entry(slot).holds(p, &self.options))
            .map(|slot| self.position[slot])
            .collect();
        hits.sort_unstable();
        hits
    }

    /// The strokes whose painted bounding box lies wholly inside `band` (the rubber band), in
    /// scene order.
    pub fn strokes_within(&self, band: Rect) -> Vec<usize> {
        let envelope = AABB::from_corners([band.x0, band.y0], [band.x1, band.y1]);
        // A stroke inside the band has its reach meeting it; its exact box decides.
        let mut hits: Vec<usize> = self
            .tree
            .locate_in_envelope_intersecting(&envelope)
            .map(|boxed| boxed.data)
            .filter(|&slot| within(self.entry(slot), band, &self.options))
            .map(|slot| self.position[slot])
            .collect();
        hits.sort_unstable();
        hits
    }

    /// [`HitIndex::strokes_at`] by looking at every stroke: the reference the tests hold the
    /// index to.
    pub fn strokes_at_by_scan(&self, p: Point) -> Vec<usize> {
        (0..self.order.len())
            .filter(|&i| self.entry(self.order[i]).holds(p, &self.options))
            .collect()
    }

    /// [`HitIndex::strokes_within`] by looking at every stroke.
    pub fn strokes_within_by_scan(&self, band: Rect) -> Vec<usize> {
        (0..self.order.len())
            .filter(|&i| within(self.entry(self.order[i]), band, &self.options))
            .collect()
    }
}

/// Whether `entry`'s painted bounding box lies wholly inside `band`.
fn within(entry: &Entry, band: Rect, options: &GeometryOptions) -> bool {
    entry
        .bounds(options)
        .is_some_and(|b| b.x0 >= band.x0 && b.x1 <= band.x1 && b.y0 >= band.y0 && b.y1 <= band.y1)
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

    /// The reach holds the painted region's box, whatever the caps, for a dot and for a
    /// stroke that folds; a hidden stroke has none.
    #[test]
    fn the_reach_holds_the_painted_region() {
        use crate::Cap;
        let folded = stroke(
            vec![
                point(300.0, 200.0, [80.0, 5.0]),
                point(320.0, 260.0, [120.0, 90.0]),
                point(290.0, 230.0, [60.0, 150.0]),
                point(340.0, 190.0, [5.0, 70.0]),
            ],
            3,
        );
        let dot = stroke(vec![point(50.0, 60.0, [7.0, 12.0]); 3], 2);
        let caps = [
            Cap::Round,
            Cap::Flat,
            Cap::Point { length: 2.5 },
            Cap::Custom {
                points: vec![[1.5, 0.8], [2.2, -1.4]],
            },
            Cap::Custom {
                points: vec![[0.3, 2.0]],
            },
        ];
        let mut checked = 0;
        for base in [straight("s", 200.0, 30.0), folded, dot] {
            for (k, cap) in caps.iter().enumerate() {
                let mut s = base.clone();
                s.caps.end = cap.clone();
                s.caps.start = caps[(k + 2) % caps.len()].clone();
                let reach = reach(&s).expect("a visible stroke has a reach");
                let region = StrokeGeometry::new(&s, &GeometryOptions::DEFAULT)
                    .region_path()
                    .bounding_box();
                assert!(
                    reach.x0 <= region.x0
                        && reach.y0 <= region.y0
                        && reach.x1 >= region.x1
                        && reach.y1 >= region.y1,
                    "caps {:?}: region {region:?} beyond {reach:?}",
                    s.caps
                );
                checked += 1;
            }
        }
        assert_eq!(checked, 15);
        let mut hidden = straight("h", 100.0, 5.0);
        hidden.hidden = true;
        assert_eq!(reach(&hidden), None);
    }
}
