//! The painted region of a stroke: everything its mesh covers, each point counted once.
//!
//! The region is the union of the mesh triangles. It stays right when an envelope folds over
//! itself (a radius larger than the skeleton's radius of curvature: its triangles invert) and
//! when the stroke overlaps itself (triangles overlap). For a symmetric round-capped stroke it is
//! the union of the stroke's disks, up to the flattening tolerance.
//!
//! The union is computed with `i_overlay` under the non-zero fill rule from contours whose
//! winding numbers are never negative: runs of consecutive strip quads whose triangles all turn
//! the same way become one polygon each (its winding is plus or minus the number of its
//! triangles covering a point, since inner edges cancel; inverted runs are reversed), a cap fan's
//! runs of triangles that turn the same way likewise, and every other triangle (those of a strip
//! quad whose two triangles turn differently) is added on its own, turned positive. Where no triangle is inverted the whole outline is such a polygon.
//!
//! Precision: `i_overlay` rounds every vertex, and every intersection point it creates, to an
//! integer grid scaled to the input's bounds. Its default 32-bit engine keeps 29 bits, a grid of
//! about 5e-7 px on a 500 px stroke, which made the painted area of a folded stroke move in steps
//! of about 1e-9 of itself as the radii change continuously: too coarse for the exact
//! deformation solver's 1e-9 tolerance. The 64-bit engine used here keeps 61 bits, a grid of
//! `2^-61` of the half-extent (about 1e-16 px at 500 px), finer than the f64 spacing of the
//! coordinates themselves; the area is then a smooth function of the vertices up to f64
//! rounding (neighbouring radius factors 1e-7 apart give first differences that agree to about
//! 4e-14 of the area on the gallery's folded strokes, against 1e-9 on the 32-bit grid), at
//! about 1.6 times the cost of the 32-bit union.
//!
//! Cost: folded strokes (a radius hundreds of times the skeleton's length) give hundreds of long
//! slivers that nearly all cross each other, most of the crossings inside the result. One boolean
//! operation over all of them meets every crossing: about 490,000 crossing edge pairs for the
//! 497 contours of one such stroke found by fuzzing, 0.8 s. The union is therefore taken as a
//! tree ([`union_tree`]): groups of [`UNION_LEAF`] consecutive contours (neighbours along the
//! stroke) first, then the unions of halves, so each operation sees only the boundaries of two
//! smaller unions and a crossing hidden inside one is gone before the next level (about 5,400
//! crossing pairs over the tree's 127 operations, 14 ms). The work is then bounded by the
//! boundaries' size rather than by the square of the slivers' count. Most slivers of a fold lie
//! inside what the rest of the stroke paints; those that surely do (with a margin) are left
//! out before the tree (`union_covering`), which changes no area and saves most of the
//! crossings.
//!
//! Degenerate pieces: where a radius is zero the two envelopes meet on the skeleton, and a
//! stretched stroke gives strip quads and runs whose vertices all lie on one line, contours of
//! zero area (up to f64 rounding, about 1e-20 of the squared extent) hundreds of pixels long.
//! On the 64-bit grid they are slivers a few grid steps wide that every neighbouring edge
//! crosses at a tiny angle; each rounded crossing tilts the pieces a little and makes new
//! crossings, and one operation of 150 vertices came out with 65,000 after 5 s (fuzz/slow,
//! `deform-timeout-689935b4c400`). Such contours cover nothing, so contours of area below
//! [`NEGLIGIBLE_AREA`] of the squared extent are left out, in the input and in the output of
//! every operation of the tree (where the union leaves slivers of the grid's width). Leaving
//! out a contour changes the union's area by at most its area; the sum left out is kept, and
//! where it exceeds [`MAX_NEGLIGIBLE_SHARE`] of the area found (a stroke that is all slivers)
//! the union is taken again with nothing left out. The area is then the same to about 1e-16
//! of itself on the slow inputs, found in well under a millisecond.
//!
//! Rate: [`Region::area_and_rate`] gives, with the area, its first-order change as the mesh's
//! vertices move (a stroke with slightly other radii, sampled at the same parameters), from
//! the flux of the vertices' motion through the region's boundary (`area_rate`), at the cost
//! of one matching of boundary edges to input edges (about 5 % of the union): what the exact
//! deformation solver's Newton steps take, where a second union would double the cost.
//!
//! Fast path: when no triangle is inverted and the outline is a simple polygon, its winding is
//! exactly one inside, so the region is the outline itself and its area is the shoelace area,
//! which then equals the mesh area. This skips the boolean operation, the common case for the
//! deformation loop.

use i_overlay::core::fill_rule::FillRule;
use i_overlay::float::simplify::SimplifyShape;
use kurbo::Point;

use crate::mesh::Mesh;
use crate::outline::shoelace;
use crate::tessellation::segment_distance;

/// The painted region as closed contours (outer boundaries with positive shoelace area, holes
/// negative, like the outline), and its area.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Region {
    pub contours: Vec<Vec<Point>>,
    pub area: f64,
}

impl Region {
    /// The painted region of `mesh`, by the fast path where it applies.
    pub fn new(mesh: &Mesh) -> Region {
        let outline = outline_points(mesh);
        let slack = inversion_slack(mesh);
        if !mesh.has_inverted_triangle(slack) && is_simple_polygon(&outline) {
            let area = shoelace(outline.iter().copied());
            return Region {
                contours: vec![outline],
                area,
            };
        }
        Region::from_union(mesh, slack)
    }

    /// The painted region of `mesh`, always through the boolean union (no fast path): the
    /// reference the fast path is tested against.
    pub fn union(mesh: &Mesh) -> Region {
        Region::from_union(mesh, inversion_slack(mesh))
    }

    /// Only the area, skipping the contour copy: the same value as `Region::new(mesh).area`.
    pub fn area_of(mesh: &Mesh) -> f64 {
        let outline = outline_points(mesh);
        let slack = inversion_slack(mesh);
        if !mesh.has_inverted_triangle(slack) && is_simple_polygon(&outline) {
            return shoelace(outline.iter().copied());
        }
        Region::from_union(mesh, slack).area
    }

    /// The area, as [`Region::area_of`], and, where the region takes the boolean union, its
    /// first-order change when every vertex of `mesh` moves to its place in the mesh `moved`
    /// gives: a mesh of the same samples
    /// ([`Tessellation::same_samples`](crate::tessellation::Tessellation::same_samples)), or
    /// none. The change is the flux of the vertices' motion through the region's boundary (see
    /// the module docs). On the fast path there is no change and `moved` is not called: the
    /// area is then a cheap shoelace, and the exact solver interpolates. `None` for the change
    /// also where the meshes have other triangles, where a boundary edge of the region lies on
    /// no edge of the union's input, or where matching the edges would pass its budget
    /// (slivers across the whole stroke).
    pub fn area_and_rate(mesh: &Mesh, moved: impl FnOnce() -> Option<Mesh>) -> (f64, Option<f64>) {
        let outline = outline_points(mesh);
        let slack = inversion_slack(mesh);
        if !mesh.has_inverted_triangle(slack) && is_simple_polygon(&outline) {
            return (shoelace(outline.iter().copied()), None);
        }
        let region = Region::from_union(mesh, slack);
        let rate = moved()
            .filter(|moved| {
                mesh.triangles == moved.triangles && mesh.vertices.len() == moved.vertices.len()
            })
            .and_then(|moved| {
                let signed: f64 = region
                    .contours
                    .iter()
                    .map(|c| shoelace(c.iter().copied()))
                    .sum();
                let rate = area_rate(mesh, &moved, &union_indices(mesh, slack), &region.contours)?;
                Some(if signed < 0.0 { -rate } else { rate })
            });
        (region.area, rate)
    }

    fn from_union(mesh: &Mesh, slack: f64) -> Region {
        let input = union_input(mesh, slack);
        let size = extent(mesh);
        let union = union_covering(&input, NEGLIGIBLE_AREA * size.powi(2), 1e-9 * size);
        let contours: Vec<Vec<Point>> = union
            .contours
            .into_iter()
            .map(|c| c.into_iter().map(|[x, y]| Point::new(x, y)).collect())
            .collect();
        let area = contours
            .iter()
            .map(|c| shoelace(c.iter().copied()))
            .sum::<f64>();
        // i_overlay's outer contours turn the same way as the outline (checked in the tests);
        // the abs only guards against a change of its convention.
        Region {
            contours,
            area: area.abs(),
        }
    }
}

/// The first-order change of the area of `region` (the union of the contours `input`, given
/// as vertex indices of `mesh`) when each vertex of `mesh` moves to its place in `moved`.
///
/// The area's first variation is the flux of the boundary's velocity through the boundary:
/// `δA = Σ ∫ v × dx` over the region's edges, with `×` the 2-D cross product of the
/// shoelace formula (`A = ½ Σ xₖ × xₖ₊₁`). Every edge of the union lies on an edge `p q` of its
/// input, which moves linearly between the velocities of `p` and `q`, so an edge `a b` at
/// parameters `u_a`, `u_b` along `p q` contributes `½ (v(u_a) + v(u_b)) × (b − a)`; the motion of
/// the crossing points along the edges adds nothing. This holds while the union keeps its
/// combinatorics, so the rate is exact to first order for a small motion. Each region edge is
/// matched to an input edge it lies on (both ends within 1e-9 of the extent of the line, inside
/// the edge's span) through a uniform grid; `None` where some edge matches none, or where the
/// grid's entries or the matching's tests pass their budget.
fn area_rate(mesh: &Mesh, moved: &Mesh, input: &[Vec<u32>], region: &[Vec<Point>]) -> Option<f64> {
    let edges: Vec<(u32, u32)> = input
        .iter()
        .flat_map(|c| (0..c.len()).map(move |k| (c[k], c[(k + 1) % c.len()])))
        .filter(|&(p, q)| mesh.position(p) != mesh.position(q))
        .collect();
    let size = extent(mesh);
    if edges.is_empty() || size <= 0.0 {
        return None;
    }
    let epsilon = 1e-9 * size;
    let (mut low, mut high) = (
        Point::new(f64::INFINITY, f64::INFINITY),
        Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for v in &mesh.vertices {
        low = Point::new(low.x.min(v.position.x), low.y.min(v.position.y));
        high = Point::new(high.x.max(v.position.x), high.y.max(v.position.y));
    }
    let cells = ((edges.len() as f64).sqrt().ceil() as usize).clamp(1, 64);
    let width = ((high.x - low.x).max(high.y - low.y) / cells as f64).max(f64::MIN_POSITIVE);
    let cell = |x: f64, low: f64| (((x - low) / width).floor().max(0.0) as usize).min(cells - 1);
    let span = |e: &(u32, u32)| {
        let (p, q) = (mesh.position(e.0), mesh.position(e.1));
        let x = cell(p.x.min(q.x) - epsilon, low.x)..=cell(p.x.max(q.x) + epsilon, low.x);
        let y = cell(p.y.min(q.y) - epsilon, low.y)..=cell(p.y.max(q.y) + epsilon, low.y);
        (x, y)
    };
    // Long slivers meet many cells, and every edge of the region may meet them all: past a
    // budget of cell entries and of matching tests (each a few multiplications), no rate,
    // and the solver interpolates instead.
    let budget = 16 * edges.len() + (1 << 16);
    let entries: usize = edges
        .iter()
        .map(|e| {
            let (x, y) = span(e);
            x.count() * y.count()
        })
        .sum();
    if entries > budget {
        return None;
    }
    let mut grid: Vec<Vec<usize>> = vec![Vec::new(); cells * cells];
    for (e, edge) in edges.iter().enumerate() {
        let (xs, ys) = span(edge);
        for y in ys {
            for x in xs.clone() {
                grid[y * cells + x].push(e);
            }
        }
    }
    let mut tests = 0usize;
    let velocity = |i: u32| moved.position(i) - mesh.position(i);
    let mut rate = 0.0;
    for contour in region {
        for k in 0..contour.len() {
            let (a, b) = (contour[k], contour[(k + 1) % contour.len()]);
            if a == b {
                continue;
            }
            let middle = a.midpoint(b);
            let candidates = &grid[cell(middle.y, low.y) * cells + cell(middle.x, low.x)];
            tests += candidates.len();
            if tests > 4 * budget {
                return None;
            }
            let on = candidates.iter().find_map(|&e| {
                let (p, q) = edges[e];
                let (origin, d) = (mesh.position(p), mesh.position(q) - mesh.position(p));
                let length = d.hypot();
                let (u, w) = (
                    (a - origin).dot(d) / (length * length),
                    (b - origin).dot(d) / (length * length),
                );
                let close = d.cross(a - origin).abs() <= epsilon * length
                    && d.cross(b - origin).abs() <= epsilon * length;
                let slack = epsilon / length;
                let inside = |u: f64| (-slack..=1.0 + slack).contains(&u);
                (close && inside(u) && inside(w)).then_some((p, q, u, w))
            });
            let (p, q, u, w) = on?;
            let (vp, vq) = (velocity(p), velocity(q));
            let along = |u: f64| vp + (vq - vp) * u;
            rate += (0.5 * (along(u) + along(w))).cross(b - a);
        }
    }
    Some(rate)
}

/// The crossings of the control polygon of `stroke` with itself: pairs of segments, not
/// neighbours, that cross at a point inside both. The skeleton follows its control polygon, and
/// where two pieces of it cross, the four envelope curves cross pairwise, so four times this is
/// an estimate of the painted region's self-crossings: the term of the boolean union's memory
/// and time that grows with the square of the control points (a star of 3,000 points crossing
/// itself 4.5 million times needs over 4.5 GB). A sweep along x: `O(n log n)` plus the pairs
/// whose x extents overlap.
pub fn control_polygon_crossings(stroke: &crate::Stroke) -> u64 {
    let p: Vec<Point> = stroke.points.iter().map(|c| Point::new(c.x, c.y)).collect();
    let mut segments: Vec<(f64, f64, usize)> = (0..p.len().saturating_sub(1))
        .map(|i| (p[i].x.min(p[i + 1].x), p[i].x.max(p[i + 1].x), i))
        .collect();
    segments.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    let across = |a: Point, b: Point, c: Point, d: Point| orient(a, b, c) * orient(a, b, d) < 0.0;
    let mut active: Vec<(f64, usize)> = Vec::new();
    let mut count = 0u64;
    for &(low, high, i) in &segments {
        active.retain(|&(end, _)| end >= low);
        let (a0, a1) = (p[i], p[i + 1]);
        for &(_, j) in &active {
            let (b0, b1) = (p[j], p[j + 1]);
            if i.abs_diff(j) > 1 && across(a0, a1, b0, b1) && across(b0, b1, a0, a1) {
                count += 1;
            }
        }
        active.push((high, i));
    }
    count
}

/// A closed contour as `i_overlay` takes it.
type Contour = Vec<[f64; 2]>;

/// The most contours handed to one boolean operation at the leaves of [`union_tree`].
const UNION_LEAF: usize = 8;

/// Contours of area below this fraction of the squared extent of the mesh are left out of the
/// union (see the module docs): far above the f64 and grid rounding of a degenerate contour
/// (1e-20 and 1e-37 of it), far below anything a stroke covers (a 1e-7 px wide sliver the
/// length of the extent).
const NEGLIGIBLE_AREA: f64 = 1e-14;

/// The most area the negligible contours left out may add up to, as a fraction of the
/// union's: beyond it the union is taken again with none left out. Far below the 1e-9 the
/// exact deformation solver works to.
const MAX_NEGLIGIBLE_SHARE: f64 = 1e-12;

/// The contours of a union, and the total area of the negligible contours left out of it.
struct Union {
    contours: Vec<Contour>,
    left_out: f64,
}

impl Union {
    fn area(&self) -> f64 {
        self.contours.iter().map(|c| contour_area(c)).sum()
    }
}

fn contour_area(contour: &[[f64; 2]]) -> f64 {
    shoelace(contour.iter().map(|&[x, y]| Point::new(x, y)))
}

/// The union of `input` by [`union_tree`], with the negligible contours left out unless they
/// add up to more than [`MAX_NEGLIGIBLE_SHARE`] of it (see the module docs).
fn union_of(input: &[Contour], negligible: f64) -> Union {
    let union = union_tree(input, negligible, &mut |_| {});
    if union.left_out > MAX_NEGLIGIBLE_SHARE * union.area().abs() {
        return union_tree(input, 0.0, &mut |_| {});
    }
    union
}

/// The union of `input`, without the triangles that the union of its polygons (the contours of
/// more than three vertices: strip runs and cap fans) covers already.
///
/// Where a strip folds, its mixed quads go in as separate triangles, long slivers that cross
/// each other hundreds of times, and nearly all of them lie inside the region the rest of the
/// stroke paints (on the apple's squashed body halves, 101 of 106 add no edge to the region's
/// boundary, and the test below leaves out 65, those clear of the boundary by the margin;
/// the union then takes 0.50 ms in place of 0.92). The union of the polygons
/// comes first; a triangle whose corners lie inside it and whose edges pass no boundary edge
/// of it closer than `margin` (nor around a whole boundary contour) lies inside it, so it
/// leaves the union unchanged and is left out; the rest are united with the polygons' union
/// (with the polygons themselves where that union has holes).
/// The margin (1e-9 of the stroke's extent) is far above the rounding of the tests and of the
/// union's grid, so a triangle is left out only where it lies inside by that much; where the
/// polygons' boundary is too large for the tests to pay, every triangle goes in.
fn union_covering(input: &[Contour], negligible: f64, margin: f64) -> Union {
    let (triangles, polygons): (Vec<&Contour>, Vec<&Contour>) =
        input.iter().partition(|contour| contour.len() == 3);
    if triangles.len() < 2 || polygons.is_empty() {
        return union_of(input, negligible);
    }
    let polygons: Vec<Contour> = polygons.into_iter().cloned().collect();
    let base = union_of(&polygons, negligible);
    let cover = Cover::new(&base.contours, margin);
    let affordable = triangles.len() * cover.edges.len() <= MAX_COVER_TESTS;
    let uncovered: Vec<Contour> = triangles
        .into_iter()
        .filter(|triangle| !(affordable && cover.covers(triangle)))
        .cloned()
        .collect();
    if uncovered.is_empty() {
        return base;
    }
    // Each contour goes into the union as a shape of its own, so the polygons' union can stand
    // for them only without holes: a hole (a contour turning the other way) would be filled,
    // as where a stroke closes a loop around a large empty middle.
    let total = base.area();
    let has_holes = base.contours.iter().any(|c| contour_area(c) * total < 0.0);
    if has_holes {
        let mut rest = polygons;
        rest.extend(uncovered);
        return union_of(&rest, negligible);
    }
    let mut rest = base.contours;
    rest.extend(uncovered);
    let mut union = union_of(&rest, negligible);
    union.left_out += base.left_out;
    union
}

/// The most triangle and boundary-edge pairs [`union_covering`] tests: each pair a few
/// comparisons, a few milliseconds in all, where the union of that many slivers takes far
/// longer.
const MAX_COVER_TESTS: usize = 1 << 20;

/// The boundary of a union, for testing which triangles it covers.
struct Cover {
    /// Every edge of every contour, with its bounding box grown by the margin.
    edges: Vec<(Point, Point, kurbo::Rect)>,
    /// One vertex of each contour.
    firsts: Vec<Point>,
    bounds: kurbo::Rect,
    margin: f64,
}

impl Cover {
    fn new(contours: &[Contour], margin: f64) -> Cover {
        let point = |[x, y]: [f64; 2]| Point::new(x, y);
        let mut edges = Vec::new();
        let mut bounds: Option<kurbo::Rect> = None;
        for contour in contours {
            for k in 0..contour.len() {
                let (a, b) = (point(contour[k]), point(contour[(k + 1) % contour.len()]));
                let rect = kurbo::Rect::from_points(a, b).inflate(margin, margin);
                bounds = Some(bounds.map_or(rect, |bounds| bounds.union(rect)));
                edges.push((a, b, rect));
            }
        }
        Cover {
            edges,
            firsts: contours
                .iter()
                .filter_map(|c| c.first().copied().map(point))
                .collect(),
            bounds: bounds.unwrap_or(kurbo::Rect::ZERO),
            margin,
        }
    }

    /// Whether the union surely covers `triangle`: its corners inside (non-zero winding), no
    /// boundary edge within the margin of its edges, and no boundary contour inside it.
    fn covers(&self, triangle: &[[f64; 2]]) -> bool {
        let corners: [Point; 3] =
            std::array::from_fn(|k| Point::new(triangle[k][0], triangle[k][1]));
        let rect = kurbo::Rect::from_points(corners[0], corners[1]).union_pt(corners[2]);
        let inside = rect.x0 >= self.bounds.x0
            && rect.y0 >= self.bounds.y0
            && rect.x1 <= self.bounds.x1
            && rect.y1 <= self.bounds.y1;
        if !rect.is_finite() || !inside {
            return false;
        }
        let sides: [(Point, Point, kurbo::Rect); 3] = std::array::from_fn(|k| {
            let (p, q) = (corners[k], corners[(k + 1) % 3]);
            (p, q, kurbo::Rect::from_points(p, q))
        });
        // One pass over the boundary: the corners' winding numbers (D. Sunday's crossing
        // count), and each edge near a side tested against it.
        let mut windings = [0i64; 3];
        for &(a, b, grown) in &self.edges {
            for (winding, &p) in windings.iter_mut().zip(&corners) {
                if a.y <= p.y {
                    if b.y > p.y && orient(a, b, p) > 0.0 {
                        *winding += 1;
                    }
                } else if b.y <= p.y && orient(a, b, p) < 0.0 {
                    *winding -= 1;
                }
            }
            if !overlaps(grown, rect) {
                continue;
            }
            for &(p, q, side) in &sides {
                if !overlaps(grown, side) {
                    continue;
                }
                // Segments that do not cross are as far apart as the nearest end of either
                // from the other (NaN counts as near).
                let apart = [
                    segment_distance(a, p, q),
                    segment_distance(b, p, q),
                    segment_distance(p, a, b),
                    segment_distance(q, a, b),
                ]
                .iter()
                .all(|&d| d > self.margin);
                if segments_meet(p, q, a, b) || !apart {
                    return false;
                }
            }
        }
        if windings.contains(&0) {
            return false;
        }
        // The boundary is clear of the triangle's edges, so each contour lies wholly inside or
        // wholly outside it.
        let turn = orient(corners[0], corners[1], corners[2]);
        !self
            .firsts
            .iter()
            .any(|&v| (0..3).all(|k| orient(corners[k], corners[(k + 1) % 3], v) * turn > 0.0))
    }
}

/// Whether two closed boxes share a point.
fn overlaps(a: kurbo::Rect, b: kurbo::Rect) -> bool {
    a.x0 <= b.x1 && b.x0 <= a.x1 && a.y0 <= b.y1 && b.y0 <= a.y1
}

/// The non-zero union of `contours` (each with a winding number never negative) as a tree of
/// boolean operations: up to [`UNION_LEAF`] contours at once, else the union of the unions of
/// the two halves (see the module docs for why). Outer contours keep the input's turn and
/// holes turn the other way, so each half's result is again a set of contours whose windings
/// are 1 inside and 0 outside, and their sum is non-zero exactly on the union. Contours of
/// area below `negligible`, in the input and in each operation's output, are left out
/// (0 leaves out none). `operation` sees each operation's input: the tests count its work.
fn union_tree(
    contours: &[Contour],
    negligible: f64,
    operation: &mut dyn FnMut(&[Contour]),
) -> Union {
    let mut union = Union {
        contours: Vec::new(),
        left_out: 0.0,
    };
    union.contours = union.tree(contours, negligible, operation);
    union
}

impl Union {
    fn tree(
        &mut self,
        contours: &[Contour],
        negligible: f64,
        operation: &mut dyn FnMut(&[Contour]),
    ) -> Vec<Contour> {
        let input = if contours.len() <= UNION_LEAF {
            self.keep(contours.to_vec(), negligible)
        } else {
            let (first, second) = contours.split_at(contours.len() / 2);
            let mut halves = self.tree(first, negligible, operation);
            halves.extend(self.tree(second, negligible, operation));
            halves
        };
        let output = non_zero_union(&input, operation);
        self.keep(output, negligible)
    }

    /// `contours` less those of area below `negligible`, whose area is added to `left_out`.
    /// Every contour handled has a winding never negative, so it covers at most its area.
    fn keep(&mut self, contours: Vec<Contour>, negligible: f64) -> Vec<Contour> {
        let mut kept = Vec::with_capacity(contours.len());
        for contour in contours {
            let area = contour_area(&contour).abs();
            if area < negligible {
                self.left_out += area;
            } else {
                kept.push(contour);
            }
        }
        kept
    }
}

/// The contours of the non-zero union of `contours`, by `i_overlay` on its 64-bit integer
/// engine (see the module docs for why not the default 32-bit one).
fn non_zero_union(contours: &[Contour], operation: &mut dyn FnMut(&[Contour])) -> Vec<Contour> {
    operation(contours);
    contours
        .simplify_shape_as::<i64>(FillRule::NonZero)
        .into_iter()
        .flatten()
        .collect()
}

fn outline_points(mesh: &Mesh) -> Vec<Point> {
    mesh.outline_indices()
        .iter()
        .map(|&i| mesh.position(i))
        .collect()
}

/// Twice the signed area below which a triangle counts as inverted: rounding noise on
/// zero-area triangles (zero radii, repeated points) must not leave the fast path.
fn inversion_slack(mesh: &Mesh) -> f64 {
    1e-12 * extent(mesh).powi(2)
}

/// The diagonal of the mesh's bounding box; 0 for an empty or non-finite mesh.
fn extent(mesh: &Mesh) -> f64 {
    let mut min = Point::new(f64::INFINITY, f64::INFINITY);
    let mut max = Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    for v in &mesh.vertices {
        min = Point::new(min.x.min(v.position.x), min.y.min(v.position.y));
        max = Point::new(max.x.max(v.position.x), max.y.max(v.position.y));
    }
    let extent = (max - min).hypot();
    if extent.is_finite() {
        extent
    } else {
        0.0
    }
}

/// Contours whose non-zero union is the union of the mesh triangles (see the module docs).
fn union_input(mesh: &Mesh, slack: f64) -> Vec<Contour> {
    union_indices(mesh, slack)
        .iter()
        .map(|contour| {
            contour
                .iter()
                .map(|&i| {
                    let p = mesh.position(i);
                    [p.x, p.y]
                })
                .collect()
        })
        .collect()
}

/// The contours of [`union_input`] as mesh vertex indices.
fn union_indices(mesh: &Mesh, slack: f64) -> Vec<Vec<u32>> {
    if !mesh.has_inverted_triangle(slack) {
        return vec![mesh.outline_indices()];
    }
    let oriented = |triangle: [u32; 3]| {
        let mut points = triangle.to_vec();
        if mesh.signed_double_area(triangle) < 0.0 {
            points.reverse();
        }
        points
    };
    let n = mesh.station_count();
    let turns: [Vec<Turn>; 2] = [0, 1].map(|side| {
        (0..n.saturating_sub(1))
            .map(|i| {
                let areas = mesh.strip_quad(side, i).map(|t| mesh.signed_double_area(t));
                if areas.iter().all(|&a| a >= -slack) {
                    Turn::Positive
                } else if areas.iter().all(|&a| a <= slack) {
                    Turn::Negative
                } else {
                    Turn::Mixed
                }
            })
            .collect()
    });
    // Mixed quads (a fold: the radial segments cross) go in as separate triangles, long thin
    // overlapping slivers; the union tree keeps their cost near linear. They used to be merged
    // into coarser quads past 256 of them, which covered more than the triangles do: 4e-4 of
    // the area on a fold of 1,404 mixed quads (`a_long_fold_is_the_union_of_its_triangles`).
    let mut contours: Vec<Vec<u32>> = Vec::new();
    for (side, turns) in turns.iter().enumerate() {
        let mut start = 0;
        while start < turns.len() {
            let turn = turns[start];
            let end = start + turns[start..].iter().take_while(|&&t| t == turn).count();
            match turn {
                Turn::Positive | Turn::Negative => {
                    let mut boundary = strip_run(side, start, end, n);
                    if turn == Turn::Negative {
                        boundary.reverse();
                    }
                    contours.push(boundary);
                }
                Turn::Mixed => {
                    for i in start..end {
                        contours.extend(mesh.strip_quad(side, i).into_iter().map(oriented));
                    }
                }
            }
            start = end;
        }
    }
    for cap in 0..2 {
        let (apex, boundary) = mesh.fan_boundary(cap);
        if mesh.fan(cap).all(|t| mesh.signed_double_area(t) >= -slack) {
            contours.push(
                std::iter::once(apex)
                    .chain(boundary.iter().copied())
                    .collect(),
            );
        } else {
            // Runs of fan triangles that turn the same way are one polygon each (the apex and
            // their stretch of the boundary), reversed when they turn negative, as the strip's
            // runs are: exact, where merging triangles into coarser ones could cover more than
            // they do (found by the geometry fuzz target: a painted area 0.7 % above the mesh
            // area, for a 60,000 px custom cap).
            let positive: Vec<bool> = mesh
                .fan(cap)
                .map(|t| mesh.signed_double_area(t) >= -slack)
                .collect();
            let mut start = 0;
            while start < positive.len() {
                let turn = positive[start];
                let end = start + positive[start..].iter().take_while(|&&p| p == turn).count();
                let mut polygon: Vec<u32> = std::iter::once(apex)
                    .chain(boundary[start..=end].iter().copied())
                    .collect();
                if !turn {
                    polygon.reverse();
                }
                contours.push(polygon);
                start = end;
            }
        }
    }
    contours
}

/// How the two triangles of a strip quad turn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Turn {
    Positive,
    Negative,
    Mixed,
}

/// The boundary of strip quads `start..end` (stations `start..=end`) of `side`, oriented like
/// the triangles it holds.
fn strip_run(side: usize, start: usize, end: usize, n: usize) -> Vec<u32> {
    let envelope = (n * (1 + side)) as u32;
    let (start, end) = (start as u32, end as u32);
    let mut out = Vec::with_capacity(2 * (end - start + 1) as usize);
    if side == 0 {
        out.push(start);
        out.extend((start..=end).map(|i| envelope + i));
        out.extend((start + 1..=end).rev());
    } else {
        out.extend(start..=end);
        out.extend((start..=end).rev().map(|i| envelope + i));
    }
    out
}

/// Whether the closed polygon through `points` is simple: no two non-adjacent edges meet and no
/// edge doubles back over its neighbour. Repeated consecutive points are ignored; fewer than
/// three distinct points is not simple. A sweep along the polygon's longer axis tests only edges
/// whose extents overlap.
pub fn is_simple_polygon(points: &[Point]) -> bool {
    let mut p: Vec<Point> = Vec::with_capacity(points.len());
    for &q in points {
        if p.last() != Some(&q) {
            p.push(q);
        }
    }
    while p.len() > 1 && p.first() == p.last() {
        p.pop();
    }
    let n = p.len();
    if n < 3 {
        return false;
    }
    let (min, max) = p.iter().fold((p[0], p[0]), |(lo, hi), q| {
        (
            Point::new(lo.x.min(q.x), lo.y.min(q.y)),
            Point::new(hi.x.max(q.x), hi.y.max(q.y)),
        )
    });
    let along_x = max.x - min.x >= max.y - min.y;
    let key = |q: Point| if along_x { q.x } else { q.y };
    // (low, high, edge) along the sweep axis, sorted by low end.
    let mut edges: Vec<(f64, f64, usize)> = (0..n)
        .map(|i| {
            let (a, b) = (key(p[i]), key(p[(i + 1) % n]));
            (a.min(b), a.max(b), i)
        })
        .collect();
    edges.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    let mut active: Vec<(f64, usize)> = Vec::new();
    for &(lo, hi, i) in &edges {
        active.retain(|&(high, _)| high >= lo);
        if active.iter().any(|&(_, j)| edges_conflict(&p, i, j)) {
            return false;
        }
        active.push((hi, i));
    }
    true
}

/// Whether edges `i` and `j` of the closed polygon `p` break simplicity.
fn edges_conflict(p: &[Point], i: usize, j: usize) -> bool {
    let n = p.len();
    let (a0, a1) = (p[i], p[(i + 1) % n]);
    let (b0, b1) = (p[j], p[(j + 1) % n]);
    if (i + 1) % n == j || (j + 1) % n == i {
        if n == 3 {
            return orient(p[0], p[1], p[2]) == 0.0;
        }
        // Adjacent: they share one end; they conflict only by doubling back along one line.
        let (shared, other_a, other_b) = if (i + 1) % n == j {
            (a1, a0, b1)
        } else {
            (b1, b0, a1)
        };
        return orient(other_a, shared, other_b) == 0.0
            && (other_a - shared).dot(other_b - shared) > 0.0;
    }
    segments_meet(a0, a1, b0, b1)
}

fn orient(a: Point, b: Point, c: Point) -> f64 {
    (b - a).cross(c - a)
}

/// Whether the closed segments `a0 a1` and `b0 b1` share a point.
fn segments_meet(a0: Point, a1: Point, b0: Point, b1: Point) -> bool {
    let d1 = orient(b0, b1, a0);
    let d2 = orient(b0, b1, a1);
    let d3 = orient(a0, a1, b0);
    let d4 = orient(a0, a1, b1);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let within = |p: Point, a: Point, b: Point| {
        p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
    };
    (d1 == 0.0 && within(a0, b0, b1))
        || (d2 == 0.0 && within(a1, b0, b1))
        || (d3 == 0.0 && within(b0, a0, a1))
        || (d4 == 0.0 && within(b1, a0, a1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(contour: &[[f64; 2]]) -> f64 {
        shoelace(contour.iter().map(|&[x, y]| Point::new(x, y)))
    }

    fn pts(list: &[(f64, f64)]) -> Vec<Point> {
        list.iter().map(|&(x, y)| Point::new(x, y)).collect()
    }

    #[test]
    fn simple_polygon_test() {
        assert!(is_simple_polygon(&pts(&[
            (0.0, 0.0),
            (10.0, 0.0),
            (10.0, 10.0),
            (0.0, 10.0)
        ])));
        // Repeated points are ignored.
        assert!(is_simple_polygon(&pts(&[
            (0.0, 0.0),
            (0.0, 0.0),
            (10.0, 0.0),
            (10.0, 10.0),
            (0.0, 10.0),
            (0.0, 0.0)
        ])));
        // A bow tie crosses itself.
        assert!(!is_simple_polygon(&pts(&[
            (0.0, 0.0),
            (10.0, 10.0),
            (10.0, 0.0),
            (0.0, 10.0)
        ])));
        // Touching at a vertex.
        assert!(!is_simple_polygon(&pts(&[
            (0.0, 0.0),
            (10.0, 0.0),
            (5.0, 5.0),
            (10.0, 10.0),
            (0.0, 10.0),
            (5.0, 5.0)
        ])));
        // A spike doubling back.
        assert!(!is_simple_polygon(&pts(&[
            (0.0, 0.0),
            (10.0, 0.0),
            (20.0, 0.0),
            (5.0, 0.0),
            (0.0, 10.0)
        ])));
        assert!(!is_simple_polygon(&pts(&[(0.0, 0.0), (1.0, 1.0)])));
        // A tall polygon sweeps along y.
        assert!(is_simple_polygon(&pts(&[
            (0.0, 0.0),
            (1.0, 0.0),
            (1.0, 100.0),
            (0.0, 100.0)
        ])));
    }

    /// Sutherland–Hodgman: the part of polygon `subject` inside the convex polygon `clip`,
    /// both with positive shoelace area.
    fn clip_convex(subject: &[Point], clip: &[Point]) -> Vec<Point> {
        let mut out = subject.to_vec();
        for i in 0..clip.len() {
            let (a, b) = (clip[i], clip[(i + 1) % clip.len()]);
            let inside = |p: Point| orient(a, b, p) >= 0.0;
            let input = std::mem::take(&mut out);
            for j in 0..input.len() {
                let (p, q) = (input[j], input[(j + 1) % input.len()]);
                if inside(p) {
                    out.push(p);
                }
                if inside(p) != inside(q) {
                    let (dp, dq) = (orient(a, b, p), orient(a, b, q));
                    out.push(p + (q - p) * (dp / (dp - dq)));
                }
            }
        }
        out
    }

    #[test]
    fn union_area_is_exact_to_f64_rounding() {
        // Two overlapping triangles at awkward coordinates: area(A ∪ B) = |A| + |B| − |A ∩ B|,
        // the intersection clipped in f64. The 32-bit engine's grid was off by about 1e-9.
        let a = pts(&[
            (12.345678901, 3.25169),
            (480.261838, 77.7777),
            (50.5, 433.0001),
        ]);
        let b = pts(&[(300.000123, 10.1), (470.98765, 420.4242), (99.9, 300.3)]);
        let [a, b] = [a, b].map(|t| {
            if shoelace(t.iter().copied()) < 0.0 {
                t.into_iter().rev().collect()
            } else {
                t
            }
        });
        let overlap = shoelace(clip_convex(&a, &b).into_iter());
        let expected = shoelace(a.iter().copied()) + shoelace(b.iter().copied()) - overlap;
        assert!(overlap > 1000.0, "the triangles must overlap: {overlap}");
        let xy = |t: &[Point]| t.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>();
        let got: f64 = non_zero_union(&[xy(&a), xy(&b)], &mut |_| {})
            .iter()
            .map(|c| area(c))
            .sum();
        assert!(
            (got - expected).abs() <= 1e-13 * expected,
            "union {got} vs {expected}"
        );
    }

    #[test]
    fn i_overlay_outer_contours_turn_like_the_outline() {
        // Positive shoelace in, positive out; the nested square is a hole with negative area.
        let square = |s: f64| vec![[0.0, 0.0], [0.0, s], [s, s], [s, 0.0]];
        let a = square(10.0);
        assert!(shoelace(a.iter().map(|&[x, y]| Point::new(x, y))) < 0.0);
        let b: Vec<[f64; 2]> = a.iter().rev().copied().collect();
        let contours = non_zero_union(&[b], &mut |_| {});
        assert_eq!(contours.len(), 1);
        let square_area = area(&contours[0]);
        assert!((square_area - 100.0).abs() < 1e-12, "{square_area}");
        let ring = vec![
            square(10.0).into_iter().rev().collect::<Vec<_>>(),
            vec![[2.0, 2.0], [2.0, 8.0], [8.0, 8.0], [8.0, 2.0]],
        ];
        let areas: Vec<f64> = non_zero_union(&ring, &mut |_| {})
            .iter()
            .map(|c| area(c))
            .collect();
        assert_eq!(areas.len(), 2);
        assert!(
            areas.iter().any(|&a| (a - 100.0).abs() < 1e-12),
            "{areas:?}"
        );
        assert!(areas.iter().any(|&a| (a + 36.0).abs() < 1e-12), "{areas:?}");
    }

    fn stroke_through(points: &[(f64, f64)]) -> crate::Stroke {
        let list: Vec<String> = points
            .iter()
            .map(|(x, y)| {
                format!(r##"{{"x":{x},"y":{y},"r":[1,1],"color":["#000000","#000000"]}}"##)
            })
            .collect();
        let scene = format!(
            r#"{{"format":"xbsc","version":1,"canvas":{{"width":1,"height":1}},"strokes":[{{"id":"s","degree":1,"points":[{}]}}]}}"#,
            list.join(",")
        );
        crate::Scene::from_json_str(&scene)
            .unwrap()
            .strokes
            .remove(0)
    }

    #[test]
    fn control_polygon_crossings_counts_proper_crossings_of_segments_not_neighbours() {
        // A pentagram drawn as an open polygon back to its start: 5 crossings; the shared
        // start and end point is a touch, not a crossing.
        let star: Vec<(f64, f64)> = (0..=5)
            .map(|k| {
                let a = std::f64::consts::TAU * (2 * k % 5) as f64 / 5.0;
                (100.0 * a.cos(), 100.0 * a.sin())
            })
            .collect();
        assert_eq!(control_polygon_crossings(&stroke_through(&star)), 5);
        // A bow tie crosses once; a zigzag, a straight line and a point never.
        let bow = [(0.0, 0.0), (10.0, 10.0), (10.0, 0.0), (0.0, 10.0)];
        assert_eq!(control_polygon_crossings(&stroke_through(&bow)), 1);
        let zigzag = [(0.0, 0.0), (1.0, 5.0), (2.0, 0.0), (3.0, 5.0), (4.0, 0.0)];
        assert_eq!(control_polygon_crossings(&stroke_through(&zigzag)), 0);
        assert_eq!(
            control_polygon_crossings(&stroke_through(&[(0.0, 0.0), (5.0, 5.0)])),
            0
        );
    }

    /// Pairs of edges of `contours` that cross at an interior point of both: the crossings a
    /// boolean operation has to find and split, the term that grows with the square of the
    /// slivers' count.
    fn crossing_pairs(contours: &[Vec<[f64; 2]>]) -> usize {
        let edges: Vec<(Point, Point)> = contours
            .iter()
            .flat_map(|c| {
                (0..c.len()).map(move |i| {
                    let ([ax, ay], [bx, by]) = (c[i], c[(i + 1) % c.len()]);
                    (Point::new(ax, ay), Point::new(bx, by))
                })
            })
            .collect();
        let mut count = 0;
        for (i, &(a0, a1)) in edges.iter().enumerate() {
            for &(b0, b1) in &edges[i + 1..] {
                let across = |p, q, r, s| orient(p, q, r) * orient(p, q, s) < 0.0;
                if across(a0, a1, b0, b1) && across(b0, b1, a0, a1) {
                    count += 1;
                }
            }
        }
        count
    }

    /// The union's input for a stroke given as scene JSON, at the fuzz targets' tolerance.
    fn union_input_of(stroke: &str) -> Vec<Vec<[f64; 2]>> {
        let scene = format!(
            r#"{{"format":"xbsc","version":1,"canvas":{{"width":1,"height":1}},"strokes":[{stroke}]}}"#
        );
        let scene = crate::Scene::from_json_str(&scene).unwrap();
        let geometry =
            crate::StrokeGeometry::new(&scene.strokes[0], &crate::GeometryOptions::tolerance(0.25));
        let mesh = &geometry.mesh;
        union_input(mesh, inversion_slack(mesh))
    }

    /// The crossing pairs the tree's operations meet, and its area. Asserts the bound: at most
    /// four crossings per input vertex over the whole tree, where one operation over all the
    /// contours would meet 40 to 160 per vertex on the inputs below.
    fn assert_union_work_is_bounded(stroke: &str) -> f64 {
        let input = union_input_of(stroke);
        let vertices: usize = input.iter().map(Vec::len).sum();
        let all_at_once = crossing_pairs(&input);
        assert!(
            all_at_once > 30 * vertices,
            "the input must be a heavy fold: {all_at_once} crossings, {vertices} vertices"
        );
        let (mut operations, mut crossings) = (0, 0);
        let union = union_tree(&input, 0.0, &mut |contours| {
            operations += 1;
            crossings += crossing_pairs(contours);
        });
        assert!(
            crossings <= 4 * vertices,
            "{crossings} crossings over {operations} operations for {vertices} vertices"
        );
        union.area().abs()
    }

    // Slow inputs of the `geometry` and `deform` fuzz targets (0.5 to 1.2 s each for the union
    // of one stroke in a release build before the tree, 10 to 18 s in the fuzz build), named by
    // their file in fuzz/slow/: folded strokes whose radii are hundreds of times their length.

    const FUZZ_SLOW_GEOMETRY_EF8E3745AB04: &str = r##"{"id":"s0","degree":2,"outlineMode":"offset","points":[{"x":-128,"y":256,"r":[12,12],"color":["#ff01f2","#ff7d09df"]},{"x":-128,"y":256,"r":[75,67],"color":["#e5e5e5","#050505"]},{"x":-112,"y":176,"r":[1,66821],"color":["#050505","#05ff01"]},{"x":-48,"y":256,"r":[63020,97],"color":["#000000","#000000"]},{"x":-48,"y":256,"r":[0,0],"color":["#000000","#000000"]},{"x":-48,"y":256,"r":[0,0],"color":["#000000","#000000"]},{"x":-48,"y":256,"r":[0,0],"color":["#000000","#000000"]}]}"##;

    #[test]
    fn fuzz_slow_geometry_ef8e3745ab04_union_work_is_bounded_and_the_area_unchanged() {
        let tree = assert_union_work_is_bounded(FUZZ_SLOW_GEOMETRY_EF8E3745AB04);
        // The tree's union is the same region as one operation over everything.
        let input = union_input_of(FUZZ_SLOW_GEOMETRY_EF8E3745AB04);
        let direct: f64 = non_zero_union(&input, &mut |_| {})
            .iter()
            .map(|c| area(c))
            .sum::<f64>()
            .abs();
        assert!(
            (tree - direct).abs() <= 1e-12 * direct,
            "{tree} vs {direct}"
        );
    }

    #[test]
    fn fuzz_slow_deform_0cb04d284aec_union_work_is_bounded() {
        assert_union_work_is_bounded(
            r##"{"id":"s0","degree":3,"outlineMode":"offset","points":[{"x":160,"y":160,"r":[36,36],"color":["#757575","#757575"]},{"x":160,"y":160,"r":[36,36],"color":["#757575","#75dede"]},{"x":256,"y":160,"r":[76851,12],"color":["#0000dc","#ffde1bde"]},{"x":-128,"y":256,"r":[0,0],"color":["#000000","#000000"]},{"x":-128,"y":256,"r":[0,0],"color":["#000000","#000000"]},{"x":-128,"y":256,"r":[0,0],"color":["#000000","#000000"]},{"x":-128,"y":256,"r":[0,0],"color":["#000000","#000000"]},{"x":-128,"y":256,"r":[0,0],"color":["#000000","#000000"]},{"x":-128,"y":256,"r":[0,0],"color":["#000000","#000000"]}]}"##,
        );
    }

    #[test]
    fn fuzz_slow_deform_09a29e8b109c_union_work_is_bounded() {
        assert_union_work_is_bounded(
            r##"{"id":"s0","degree":3,"outlineMode":"offset","points":[{"x":16,"y":16,"r":[77861,53893],"color":["#6bded5fe","#5d0526"]},{"x":176,"y":256,"r":[12,4],"color":["#555556de","#de6b0e"]},{"x":-96,"y":-1000000,"r":[0,0],"color":["#000000","#000000"]},{"x":-96,"y":-1000000,"r":[0,0],"color":["#000000","#000000"]},{"x":-96,"y":-1000000,"r":[0,0],"color":["#000000","#000000"]},{"x":-96,"y":-1000000,"r":[0,0],"color":["#000000","#000000"]},{"x":-96,"y":-1000000,"r":[0,0],"color":["#000000","#000000"]}]}"##,
        );
    }

    /// Asserts that the union of `stroke`'s mesh at the deformation's tolerance (0.1 px) leaves
    /// out its degenerate contours, that no operation of the tree is handed more vertices than
    /// the whole input holds (where the degenerate slivers blew one operation up from 150 to
    /// 65,000 vertices), and that the area is `reference`, the union with nothing left out
    /// (computed before the change, in 1 to 10 s), to 1e-12 of itself.
    fn assert_degenerate_contours_are_left_out(stroke: &str, reference: f64) {
        let scene = format!(
            r#"{{"format":"xbsc","version":1,"canvas":{{"width":1,"height":1}},"strokes":[{stroke}]}}"#
        );
        let scene = crate::Scene::from_json_str(&scene).unwrap();
        let geometry = crate::StrokeGeometry::new(&scene.strokes[0], &Default::default());
        let mesh = &geometry.mesh;
        let input = union_input(mesh, inversion_slack(mesh));
        let vertices: usize = input.iter().map(Vec::len).sum();
        let negligible = NEGLIGIBLE_AREA * extent(mesh).powi(2);
        let degenerate = input
            .iter()
            .filter(|c| contour_area(c).abs() < negligible)
            .count();
        assert!(degenerate > 0, "the input must hold a degenerate contour");
        let mut largest = 0;
        let union = union_tree(&input, negligible, &mut |contours| {
            largest = largest.max(contours.iter().map(Vec::len).sum::<usize>());
        });
        assert!(
            largest <= vertices,
            "an operation was handed {largest} vertices, the input holds {vertices}"
        );
        let area = Region::new(mesh).area;
        assert!(
            union.left_out <= MAX_NEGLIGIBLE_SHARE * area,
            "{}",
            union.left_out
        );
        assert!(
            (area - reference).abs() <= 1e-12 * reference,
            "{area} vs {reference}"
        );
    }

    /// `deform-de802ce56adf` (an 11-point stroke folding back along itself, stretched 84.76
    /// times along y, exact, the first radius locked: 2.9 s in a release build): the slowest of
    /// its trial shapes, whose union took 3.9 s.
    #[test]
    fn fuzz_slow_deform_de802ce56adf_degenerate_contours_are_left_out() {
        assert_degenerate_contours_are_left_out(
            r##"{"id":"s0","degree":4,"outlineMode":"offset","points":[{"x":0.9438414346389806,"y":6780.8,"r":[13,0.17670706433486225],"color":["#0d0d0d","#0d0d0d"]},{"x":0.9438414346389806,"y":6780.8,"r":[0.17670706433486225,0.17670706433486225],"color":["#0d0d0d","#0d0d0d"]},{"x":1.1326097215667768,"y":8136.960000000001,"r":[0,0.004594383672706418],"color":["#0d0d0d","#0d0d0d"],"outer":[null,"#c8c8c8c8"]},{"x":-1.1326097215667768,"y":-8136.960000000001,"r":[0.516528341901905,0.516528341901905],"color":["#c8c8c8c8","#c8c8c8c8"],"outer":["#c8c8c8c8","#c8c8c8c8"]},{"x":-1.1326097215667768,"y":-8136.960000000001,"r":[0.5165283419019051,0.5165283419019051],"color":["#c87ac8c8","#c8c8c8c8"],"outer":["#c8c8c8c8","#0d0d0d"]},{"x":0.9438414346389806,"y":6780.8,"r":[0.17670706433486225,0.17670706433486225],"color":["#0dc8c8c8","#c8c8c8c8"],"outer":["#c8c8c8c8","#c8c8c8c8"]},{"x":-1.1326097215667768,"y":-8136.960000000001,"r":[0.5165283419019051,0.5165283419019051],"color":["#c8c8c8c8","#c8c8c8"]},{"x":0.9438414346389806,"y":6780.8,"r":[0.17670706433486225,0.17670706433486225],"color":["#0d0d0d","#0d0d0d"]},{"x":0.9438414346389806,"y":6780.8,"r":[0,0],"color":["#000000","#000000"],"outer":["#000000","#000000"]},{"x":0.9438414346389806,"y":6780.8,"r":[0,0],"color":["#000000","#000000"],"outer":["#000000","#000000"]},{"x":0.9438414346389806,"y":6780.8,"r":[0,0],"color":["#000000","#000000"],"outer":["#000000","#000000"]}]}"##,
            10272.723514457795,
        );
    }

    /// `deform-timeout-689935b4c400` (the same stroke stretched 33.56 times along x, annealed 14
    /// iterations: 28 s in a release build, over 120 s in the fuzz build): its final shape, one
    /// of whose unions took 5 s and gave 65,471 vertices from 150.
    #[test]
    fn fuzz_slow_deform_timeout_689935b4c400_degenerate_contours_are_left_out() {
        assert_degenerate_contours_are_left_out(
            r##"{"id":"s0","degree":4,"outlineMode":"offset","points":[{"x":2684.8,"y":2.3837902264600714,"r":[13,0.5136109832946476],"color":["#929292","#00620d"]},{"x":2684.8,"y":2.3837902264600714,"r":[0.5148995463327088,1.4881121289077892],"color":["#c8c8c8c8","#c80d0d"]},{"x":3221.76,"y":2.860548271752086,"r":[0,0.013347581594771347],"color":["#0d0d0d","#0d0d0d"],"outer":[null,"#c8c8c8c8"]},{"x":-3221.76,"y":-2.860548271752086,"r":[1.4558533402508202,1.511848153582962],"color":["#c8c8c8c8","#c8c8c8c8"],"outer":["#c8c8c8c8","#c8c8c8c8"]},{"x":-3221.76,"y":-2.860548271752086,"r":[1.474120764354538,1.5481236208005706],"color":["#c8c8c8c8","#c8c8c8c8"],"outer":["#c8c8c8c8","#0d0d0d"]},{"x":2684.8,"y":2.3837902264600714,"r":[0.49554048527539873,0.5121109036196673],"color":["#0d0d0d","#0d0d0d"]},{"x":2684.8,"y":2.3837902264600714,"r":[2.2988884525073523,0],"color":["#000000","#000000"],"outer":["#000000","#000000"]},{"x":2684.8,"y":2.3837902264600714,"r":[0,0],"color":["#000000","#000000"],"outer":["#000000","#000000"]},{"x":2684.8,"y":2.3837902264600714,"r":[0,0],"color":["#000000","#000000"],"outer":["#000000","#000000"]},{"x":2684.8,"y":2.3837902264600714,"r":[0,0],"color":["#000000","#000000"],"outer":["#000000","#000000"]},{"x":2684.8,"y":2.3837902264600714,"r":[0,0],"color":["#000000","#000000"],"outer":["#000000","#000000"]}]}"##,
            11793.59518589834,
        );
    }

    /// The squashed apple's body half (a fold: side 1's envelope folds over itself) with all
    /// radii times `factor`.
    fn folded_apple_body(factor: f64) -> crate::Stroke {
        let text = include_str!("../../../examples/apple.json");
        let scene = crate::Scene::from_json_str(text).unwrap();
        let pivot = crate::deform::control_point_centre(scene.strokes.iter()).unwrap();
        let squash = crate::deform::Squash::new(0.6);
        let mut stroke = scene.strokes[0].clone();
        let direction = squash.check().unwrap();
        crate::deform::squash_shape(&mut stroke, pivot, direction, &squash, &Default::default())
            .unwrap();
        for point in &mut stroke.points {
            point.r = point.r.map(|r| r * factor);
        }
        stroke
    }

    /// The rate of the painted area is its derivative: on the folded apple body at two radius
    /// factors (the union path; a stroke that folds nowhere takes the fast path, which gives
    /// the area alone), the rate toward
    /// radii 1e-7 larger (the exact solver's step) matches the central difference of the
    /// painted area over radius factors 1e-6 apart (the samples unchanged), to 1e-6 of itself
    /// (the vertices' motion is linear only to first order: 5e-6 off toward radii 1e-6
    /// larger), and the area is the painted area.
    #[test]
    fn the_area_rate_is_the_derivative_of_the_painted_area() {
        let plain = crate::test_support::stroke(
            [(0.0, 0.0), (60.0, 80.0), (120.0, -40.0), (200.0, 30.0)]
                .iter()
                .map(|&(x, y)| crate::test_support::point(x, y, [8.0, 5.0]))
                .collect(),
            3,
        );
        let scaled = |stroke: &crate::Stroke, factor: f64| {
            let mut stroke = stroke.clone();
            for point in &mut stroke.points {
                point.r = point.r.map(|r| r * factor);
            }
            stroke
        };
        let tolerance = crate::GeometryOptions::DEFAULT.tolerance;
        // The fast path gives the area alone.
        let (area, rate) =
            crate::painted_area_and_rate(&plain, &scaled(&plain, 1.0 + 1e-7), tolerance);
        assert_eq!((area, rate), (crate::painted_area(&plain, tolerance), None));
        for stroke in [folded_apple_body(0.915), folded_apple_body(1.0)] {
            let mesh = crate::StrokeGeometry::new(&stroke, &Default::default()).mesh;
            assert!(mesh.has_inverted_triangle(inversion_slack(&mesh)));
            let (area, rate) =
                crate::painted_area_and_rate(&stroke, &scaled(&stroke, 1.0 + 1e-7), tolerance);
            assert_eq!(area, crate::painted_area(&stroke, tolerance));
            let rate = rate.expect("the same samples") / 1e-7;
            let h = 1e-6;
            let difference = (crate::painted_area(&scaled(&stroke, 1.0 + h), tolerance)
                - crate::painted_area(&scaled(&stroke, 1.0 - h), tolerance))
                / (2.0 * h);
            assert!(
                (rate - difference).abs() <= 1e-6 * difference.abs(),
                "rate {rate} vs difference {difference}"
            );
        }
        // Other samples give no rate.
        let stroke = folded_apple_body(0.915);
        let (_, rate) = crate::painted_area_and_rate(&stroke, &scaled(&stroke, 1.2), tolerance);
        assert_eq!(rate, None);
    }

    /// On a slow folded stroke of the geometry fuzz target (radii tens of thousands of times
    /// its length: every sliver crosses the whole extent), the area with the rate is the area
    /// alone, and the rate, where the matching stays within its budget, is finite.
    #[test]
    fn the_rate_of_heavy_folds_is_bounded_and_the_area_unchanged() {
        let scene = format!(
            r#"{{"format":"xbsc","version":1,"canvas":{{"width":1,"height":1}},"strokes":[{FUZZ_SLOW_GEOMETRY_EF8E3745AB04}]}}"#
        );
        let scene = crate::Scene::from_json_str(&scene).unwrap();
        let stroke = &scene.strokes[0];
        let mut moved = stroke.clone();
        for point in &mut moved.points {
            point.r = point.r.map(|r| r * (1.0 + 1e-7));
        }
        let (area, rate) = crate::painted_area_and_rate(stroke, &moved, 0.25);
        assert_eq!(area, crate::painted_area(stroke, 0.25));
        assert!(rate.is_none_or(f64::is_finite), "{rate:?}");
    }

    /// The union that leaves out covered triangles and the union of every contour, for the
    /// mesh of `stroke` at `tolerance`: (their areas, the triangles left out, the triangles).
    fn covering_against_full(stroke: &crate::Stroke, tolerance: f64) -> (f64, f64, usize, usize) {
        let mesh =
            crate::StrokeGeometry::new(stroke, &crate::GeometryOptions::tolerance(tolerance)).mesh;
        let input = union_input(&mesh, inversion_slack(&mesh));
        let size = extent(&mesh);
        let negligible = NEGLIGIBLE_AREA * size.powi(2);
        let full = union_of(&input, negligible).area().abs();
        let covering = union_covering(&input, negligible, 1e-9 * size);
        let triangles: Vec<&Contour> = input.iter().filter(|c| c.len() == 3).collect();
        let polygons: Vec<Contour> = input.iter().filter(|c| c.len() != 3).cloned().collect();
        let left_out = if polygons.is_empty() {
            0
        } else {
            let base = union_of(&polygons, negligible);
            let cover = Cover::new(&base.contours, 1e-9 * size);
            triangles.iter().filter(|t| cover.covers(t)).count()
        };
        (covering.area().abs(), full, left_out, triangles.len())
    }

    /// On the squashed apple's folded body half, at and near the exact solver's factors,
    /// leaving out the triangles the strip runs and caps cover (over half of them: 65 of the
    /// 106 at the solution) keeps the area of the union of every contour to 1e-12 of itself.
    #[test]
    fn leaving_out_covered_triangles_keeps_the_apple_body_area() {
        for factor in [1.0, 0.9152, 0.915271, 0.8] {
            let (covering, full, left_out, triangles) =
                covering_against_full(&folded_apple_body(factor), 0.1);
            assert!(
                (covering - full).abs() <= 1e-12 * full,
                "factor {factor}: {covering} vs {full}"
            );
            assert!(
                2 * left_out >= triangles && triangles >= 70,
                "factor {factor}: {left_out} of {triangles} triangles left out"
            );
        }
    }

    /// A stroke of the geometry fuzz target whose skeleton closes a loop a million pixels long
    /// around an empty middle: the polygons' union has a hole, which leaving out the covered
    /// triangles once filled (a painted area of 1.15e10 against a mesh area of 6.3e7). The
    /// area is the union of every contour's, to 1e-10 (3.4e-11 apart: at this extent the
    /// union's grid rounds the crossings the left-out triangles would add; still far below the
    /// 1e-9 the exact solver works to), and at most the mesh area.
    #[test]
    fn fuzz_geometry_loop_around_a_hole_keeps_its_hole() {
        use crate::test_support::point;
        let mut stroke = crate::test_support::stroke(
            vec![
                point(48.0, 48.0, [62.0, 62.0]),
                point(48.0, 48.0, [33.0, 62.0]),
                point(48.0, -128.0, [0.0, 0.0]),
                point(-128.0, -999857.0, [62.0, 62.0]),
                point(52688.0, 52688.0, [0.0, 0.0]),
                point(48.0, 48.0, [62.0, 62.0]),
                point(48.0, 48.0, [0.0, 0.0]),
                point(48.0, 48.0, [0.946, 0.946]),
            ],
            4,
        );
        let tip = crate::scene::Cap::Point { length: 69.63 };
        stroke.caps = crate::scene::Caps {
            start: tip.clone(),
            end: tip,
        };
        let (covering, full, _, _) = covering_against_full(&stroke, 0.25);
        assert!(
            (covering - full).abs() <= 1e-10 * full,
            "{covering} vs {full}"
        );
        let geometry =
            crate::StrokeGeometry::new(&stroke, &crate::GeometryOptions::tolerance(0.25));
        let (mesh, painted) = (geometry.mesh_area(), geometry.painted_area());
        assert!(
            painted <= mesh * (1.0 + 1e-9),
            "painted {painted} above the mesh's {mesh}"
        );
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig { cases: 48, ..Default::default() })]

        /// On random strokes whose radii fold their envelopes (side 1's radius up to twice the
        /// span of the control points), leaving out the covered triangles (most of them on
        /// most of these strokes, none on a few) keeps the area of the union of every contour
        /// to 1e-12 of itself.
        #[test]
        fn leaving_out_covered_triangles_keeps_the_area(
            points in proptest::collection::vec(
                (0.0..200.0f64, 0.0..200.0f64, 0.0..400.0f64, 0.0..60.0f64),
                3..7,
            ),
            degree in 2usize..=3,
            offset in proptest::prelude::any::<bool>(),
        ) {
            let mut stroke = crate::test_support::stroke(
                points
                    .iter()
                    .map(|&(x, y, r1, r2)| crate::test_support::point(x, y, [r1, r2]))
                    .collect(),
                degree,
            );
            if offset {
                stroke.outline_mode = crate::scene::OutlineMode::Offset;
            }
            let (covering, full, _, _) = covering_against_full(&stroke, 0.25);
            proptest::prop_assert!(
                (covering - full).abs() <= 1e-12 * full.max(1.0),
                "{} vs {}", covering, full
            );
        }
    }

    /// A tight arc whose side-1 radius (2,000 px) is far beyond its curvature radius, at a
    /// 0.001 px tolerance: 1,404 strip quads whose triangles turn both ways. The painted region
    /// is the union of the mesh's triangles, each on its own: at most the mesh area, and the
    /// same area as a union of every triangle taken separately (when quads past 256 were merged
    /// into coarser ones, the region covered 4.2e-4 more than the triangles do).
    #[test]
    fn a_long_fold_is_the_union_of_its_triangles() {
        let point = |x: f64, y: f64| {
            format!(r##"{{"x":{x},"y":{y},"r":[2000,5],"color":["#000000","#000000"]}}"##)
        };
        let scene = format!(
            r#"{{"format":"xbsc","version":1,"canvas":{{"width":1,"height":1}},"strokes":[{{"id":"s","degree":2,"points":[{},{},{}]}}]}}"#,
            point(0.0, 0.0),
            point(100.0, 200.0),
            point(200.0, 0.0)
        );
        let scene = crate::Scene::from_json_str(&scene).unwrap();
        let geometry = crate::StrokeGeometry::new(
            &scene.strokes[0],
            &crate::GeometryOptions::tolerance(0.001),
        );
        let mesh = &geometry.mesh;
        let slack = inversion_slack(mesh);
        let mixed = (0..mesh.station_count() - 1)
            .filter(|&i| {
                let a = mesh.strip_quad(0, i).map(|t| mesh.signed_double_area(t));
                a.iter().any(|&x| x > slack) && a.iter().any(|&x| x < -slack)
            })
            .count();
        assert!(mixed > 1000, "the fold must be long: {mixed} mixed quads");
        let triangles: Vec<Contour> = mesh
            .triangles
            .iter()
            .map(|&t| {
                let mut points: Vec<[f64; 2]> = t
                    .iter()
                    .map(|&i| [mesh.position(i).x, mesh.position(i).y])
                    .collect();
                if mesh.signed_double_area(t) < 0.0 {
                    points.reverse();
                }
                points
            })
            .collect();
        let every_triangle = union_tree(&triangles, 0.0, &mut |_| {}).area().abs();
        let painted = geometry.painted_area();
        assert!(
            painted <= geometry.mesh_area(),
            "{painted} {}",
            geometry.mesh_area()
        );
        assert!(
            (painted - every_triangle).abs() <= 1e-12 * every_triangle,
            "{painted} vs {every_triangle}"
        );
    }

    /// Found by the `geometry` fuzz target (crash-af6080d0): a 60,000 px custom start cap whose
    /// fan has inverted triangles. Its triangles used to be merged into at most 256 coarser
    /// ones, which covered more than they did: a painted area 0.7 % above the mesh area, which
    /// a union of the mesh's own triangles can never be.
    #[test]
    fn fuzz_geometry_af6080d0_the_painted_area_is_at_most_the_mesh_area() {
        let stroke = r##"{"id":"s0","degree":5,"colorMode":"radial","caps":{"start":{"shape":"custom","points":[[-12.539634146341463,-12.539634146341463],[-12.539634146341463,-12.539634146341463],[-12.539634146341463,-42.198170731707314],[0,0],[0,0],[0,0]]},"end":{"shape":"round"}},"points":[{"x":144,"y":144,"r":[60765,63279],"color":["#02e6e6","#e6e6e6"],"outer":["#000000","#000000"]},{"x":144,"y":144,"r":[0,0],"color":["#000000","#000000"],"outer":["#000000","#000000"]},{"x":144,"y":144,"r":[0,0],"color":["#000000","#000000"],"outer":["#000000","#000000"]},{"x":144,"y":144,"r":[0,0],"color":["#000000","#000000"],"outer":["#000000","#000000"]},{"x":144,"y":144,"r":[0,0],"color":["#000000","#000000"],"outer":["#000000","#000000"]},{"x":144,"y":144,"r":[0,0],"color":["#000000","#00009e"],"outer":["#000000",null]},{"x":-128,"y":112,"r":[0,5],"color":["#050505","#efefefef"]},{"x":0,"y":0,"r":[77,77],"color":["#efefefef","#010000"]},{"x":0,"y":0,"r":[77,77],"color":["#efefefef","#efefefef"]}]}"##;
        let scene = format!(
            r#"{{"format":"xbsc","version":1,"canvas":{{"width":1,"height":1}},"strokes":[{stroke}]}}"#
        );
        let scene = crate::Scene::from_json_str(&scene).unwrap();
        let geometry =
            crate::StrokeGeometry::new(&scene.strokes[0], &crate::GeometryOptions::tolerance(0.25));
        let (mesh_area, painted) = (geometry.mesh_area(), geometry.painted_area());
        assert!(geometry.mesh.has_inverted_triangle(0.0));
        assert!(
            painted <= mesh_area * (1.0 + 1e-9),
            "painted {painted} above the mesh area {mesh_area}"
        );
        // Well above the biggest triangle alone: the union covers the fan.
        assert!(painted > 0.5 * mesh_area, "{painted} {mesh_area}");
    }
}
