//! The closed outline of a stroke: envelope 1 from start to end, the end cap, envelope 2 from end
//! to start, the start cap — flattened to a polyline whose vertices carry their colours.
//!
//! Orientation: walking the outline in vertex order, the stroke's interior is on the walker's
//! RIGHT as seen on screen (y pointing down). Equivalently its shoelace area
//! `Σ (x_i y_{i+1} − x_{i+1} y_i) / 2` is positive when nothing folds. The diffusion
//! constraints rely on this to put inner colours on the inside.

use kurbo::{BezPath, Point};

use crate::cap::End;
use crate::envelope::Side;
use crate::skeleton::{blend_set_weights, mix, Rgba, Skeleton};
use crate::tessellation::Tessellation;

/// Which part of the outline a vertex is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum OutlinePart {
    Envelope(Side),
    Cap(End),
}

/// One vertex of the flattened outline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutlineVertex {
    pub position: Point,
    /// The skeleton parameter: the station's `t` on envelopes, 0 or 1 on the caps.
    pub t: f64,
    pub part: OutlinePart,
    /// The mesh attribute `across`: −1 on envelope 1, +1 on envelope 2, from −1 to +1 along a
    /// cap (see [`CapCurve::across`](crate::cap::CapCurve::across)).
    pub across: f64,
    /// The stroke's own colour here: side `k`'s inner colour on envelope `k`, blended from side
    /// 1's to side 2's along a cap (`(1 − s) colour_1 + s colour_2` at cap parameter `s`).
    pub inner: Rgba,
    /// The colour just outside: side `k`'s outer colour on envelope `k`
    /// ([`Skeleton::outer_color`]); on a cap the set entries of the two end outer colours blended
    /// with weights `1 − s` and `s`, unset where the set weights sum below one half.
    pub outer: Option<Rgba>,
}

/// The closed outline polyline (the last vertex joins the first).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outline {
    pub vertices: Vec<OutlineVertex>,
}

impl Outline {
    /// The outline of `tessellation`, coloured from `skeleton`.
    pub fn new(skeleton: &Skeleton, tessellation: &Tessellation) -> Outline {
        let stations = &tessellation.stations;
        let mut vertices = Vec::with_capacity(
            2 * stations.len()
                + tessellation
                    .caps
                    .iter()
                    .map(|c| c.points.len())
                    .sum::<usize>(),
        );
        let envelope_vertex = |index: usize, side: Side| {
            let station = &stations[index];
            let k = side.index();
            let sample = skeleton.eval(station.t);
            OutlineVertex {
                position: station.envelope[k],
                t: station.t,
                part: OutlinePart::Envelope(side),
                across: [-1.0, 1.0][k],
                inner: sample.color[k],
                outer: sample.outer[k],
            }
        };
        let cap_vertices = |end: End| {
            let cap = &tessellation.caps[match end {
                End::Start => 0,
                End::End => 1,
            }];
            let t = end.t();
            let inner = skeleton.inner_colors(t);
            let outer = [skeleton.outer_color(t, 0), skeleton.outer_color(t, 1)];
            let interior = cap
                .points
                .get(1..cap.points.len().saturating_sub(1))
                .unwrap_or(&[]);
            interior
                .iter()
                .map(|&(s, position)| OutlineVertex {
                    position,
                    t,
                    part: OutlinePart::Cap(end),
                    across: cap.curve.across(s),
                    inner: mix(inner[0], inner[1], s),
                    outer: blend_outer(outer, s),
                })
                .collect::<Vec<_>>()
        };
        vertices.extend((0..stations.len()).map(|i| envelope_vertex(i, Side::One)));
        vertices.extend(cap_vertices(End::End));
        vertices.extend(
            (0..stations.len())
                .rev()
                .map(|i| envelope_vertex(i, Side::Two)),
        );
        vertices.extend(cap_vertices(End::Start).into_iter().rev());
        Outline { vertices }
    }

    /// The vertex positions in order.
    pub fn points(&self) -> impl ExactSizeIterator<Item = Point> + '_ {
        self.vertices.iter().map(|v| v.position)
    }

    /// One part of the outline as an open polyline in outline order. Cap polylines include the
    /// envelope end points they join, so every part can be drawn on its own.
    pub fn part(&self, part: OutlinePart) -> Vec<Point> {
        let own = self
            .vertices
            .iter()
            .filter(|v| v.part == part)
            .map(|v| v.position);
        match part {
            OutlinePart::Envelope(_) => own.collect(),
            OutlinePart::Cap(end) => {
                let (before, after) = self.cap_neighbours(end);
                std::iter::once(before)
                    .chain(own)
                    .chain(std::iter::once(after))
                    .collect()
            }
        }
    }

    /// The envelope vertices a cap joins, in outline order.
    fn cap_neighbours(&self, end: End) -> (Point, Point) {
        let side_one: Vec<&OutlineVertex> = self
            .vertices
            .iter()
            .filter(|v| v.part == OutlinePart::Envelope(Side::One))
            .collect();
        let side_two: Vec<&OutlineVertex> = self
            .vertices
            .iter()
            .filter(|v| v.part == OutlinePart::Envelope(Side::Two))
            .collect();
        match (
            side_one.first(),
            side_one.last(),
            side_two.first(),
            side_two.last(),
        ) {
            (Some(first1), Some(last1), Some(first2), Some(last2)) => match end {
                End::End => (last1.position, first2.position),
                End::Start => (last2.position, first1.position),
            },
            _ => (Point::ORIGIN, Point::ORIGIN),
        }
    }

    /// The shoelace area `Σ (x_i y_{i+1} − x_{i+1} y_i) / 2`: positive for the outline's
    /// orientation, and the enclosed area when the outline is simple.
    pub fn signed_area(&self) -> f64 {
        shoelace(self.points())
    }

    /// The outline as a closed path of line segments.
    pub fn to_bez_path(&self) -> BezPath {
        let mut path = BezPath::new();
        let mut points = self.points();
        if let Some(first) = points.next() {
            path.move_to(first);
            for p in points {
                path.line_to(p);
            }
            path.close_path();
        }
        path
    }

    /// SVG path data (`M x y L … Z`) of [`Outline::to_bez_path`].
    pub fn to_svg(&self) -> String {
        self.to_bez_path().to_svg()
    }
}

fn blend_outer(outer: [Option<Rgba>; 2], s: f64) -> Option<Rgba> {
    let mut sum = [0.0; 4];
    let mut weight = 0.0;
    for (color, w) in outer.iter().zip([1.0 - s, s]) {
        if let Some(color) = color {
            weight += w;
            for (acc, c) in sum.iter_mut().zip(color) {
                *acc += w * c;
            }
        }
    }
    blend_set_weights(sum, weight)
}

/// The shoelace area of a closed polygon: positive when, on a y-down screen, the interior is on
/// the right of the walking direction.
pub fn shoelace(points: impl Iterator<Item = Point>) -> f64 {
    let mut points = points.peekable();
    let Some(&first) = points.peek() else {
        return 0.0;
    };
    // Relative to the first point, so that far-from-origin strokes keep their precision.
    let mut twice = 0.0;
    let mut previous = kurbo::Vec2::ZERO;
    for p in points.skip(1) {
        let p = p - first;
        twice += previous.cross(p);
        previous = p;
    }
    0.5 * twice
}
