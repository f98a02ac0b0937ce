//! The triangle mesh of a stroke (the paper's Fig. 12) and its area.
//!
//! For each side, a strip of triangles between the skeleton and that side's envelope at the same
//! stations, and for each cap a fan from the skeleton end point through the flattened cap. With
//! `n` stations the vertex layout is: skeleton points `0..n`, side 1's envelope `n..2n`,
//! side 2's `2n..3n`, then the cap-only vertices. Every triangle is listed in the outline's
//! orientation (positive shoelace area, interior on the right on a y-down screen) while nothing
//! folds; a triangle whose signed area is negative is *inverted*: the envelope folds over itself
//! there (a radius larger than the skeleton's radius of curvature) or the cap bends back.
//!
//! The renderer interpolates the vertex attributes `(t, across)` over each triangle and asks
//! [`Skeleton::color_at`](crate::Skeleton::color_at) for the colour.

use kurbo::Point;

use crate::tessellation::Tessellation;

/// One mesh vertex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshVertex {
    pub position: Point,
    /// The skeleton parameter, in `[0, 1]` (0 or 1 on the caps).
    pub t: f64,
    /// −1 on side 1's envelope, 0 on the skeleton, +1 on side 2's envelope; from −1 to +1 along
    /// a cap.
    pub across: f64,
}

/// The stroke's triangle mesh.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub vertices: Vec<MeshVertex>,
    /// Vertex indices, three a triangle.
    pub triangles: Vec<[u32; 3]>,
    /// The number of stations (skeleton vertices).
    stations: usize,
    /// Each cap's boundary vertices in outline order (start cap, end cap); fan apexes are the
    /// first and last skeleton vertex.
    fans: [Vec<u32>; 2],
}

impl Mesh {
    pub fn new(tessellation: &Tessellation) -> Mesh {
        let stations = &tessellation.stations;
        let n = stations.len();
        let cap_extra: usize = tessellation
            .caps
            .iter()
            .map(|c| c.points.len().saturating_sub(2))
            .sum();
        let mut vertices = Vec::with_capacity(3 * n + cap_extra);
        vertices.extend(stations.iter().map(|s| MeshVertex {
            position: s.point,
            t: s.t,
            across: 0.0,
        }));
        for (k, across) in [(0, -1.0), (1, 1.0)] {
            vertices.extend(stations.iter().map(|s| MeshVertex {
                position: s.envelope[k],
                t: s.t,
                across,
            }));
        }
        let mut fans: [Vec<u32>; 2] = Default::default();
        for (index, cap) in tessellation.caps.iter().enumerate() {
            let t = cap.curve.end.t();
            let side_one = (n + if index == 0 { 0 } else { n - 1 }) as u32;
            let side_two = side_one + n as u32;
            let mut boundary = Vec::with_capacity(cap.points.len());
            boundary.push(side_one);
            for &(s, position) in cap
                .points
                .get(1..cap.points.len().saturating_sub(1))
                .unwrap_or(&[])
            {
                boundary.push(vertices.len() as u32);
                vertices.push(MeshVertex {
                    position,
                    t,
                    across: cap.curve.across(s),
                });
            }
            boundary.push(side_two);
            if index == 0 {
                // The outline walks the start cap from side 2 to side 1.
                boundary.reverse();
            }
            fans[index] = boundary;
        }
        let mut mesh = Mesh {
            vertices,
            triangles: Vec::new(),
            stations: n,
            fans,
        };
        let mut triangles = Vec::with_capacity(4 * n + cap_extra + 2);
        for i in 0..n.saturating_sub(1) {
            triangles.extend(mesh.strip_quad(0, i));
            triangles.extend(mesh.strip_quad(1, i));
        }
        for cap in 0..2 {
            triangles.extend(mesh.fan(cap));
        }
        mesh.triangles = triangles;
        mesh
    }

    /// The number of stations along the skeleton.
    pub fn station_count(&self) -> usize {
        self.stations
    }

    /// The two triangles between stations `i` and `i + 1` on side `side` (0 or 1), oriented like
    /// the outline.
    pub(crate) fn strip_quad(&self, side: usize, i: usize) -> [[u32; 3]; 2] {
        self.strip_quad_between(side, i, i + 1)
    }

    /// The two triangles between stations `i` and `j` on side `side`, as in
    /// [`Mesh::strip_quad`].
    pub(crate) fn strip_quad_between(&self, side: usize, i: usize, j: usize) -> [[u32; 3]; 2] {
        let n = self.stations as u32;
        let (c0, c1) = (i as u32, j as u32);
        let envelope = n * (1 + side as u32);
        let (e0, e1) = (envelope + c0, envelope + c1);
        if side == 0 {
            [[c0, e0, e1], [c0, e1, c1]]
        } else {
            [[c0, c1, e1], [c0, e1, e0]]
        }
    }

    /// The fan of cap `cap` (0 start, 1 end), oriented like the outline.
    pub(crate) fn fan(&self, cap: usize) -> impl Iterator<Item = [u32; 3]> + '_ {
        let (apex, boundary) = self.fan_boundary(cap);
        boundary.windows(2).map(move |w| [apex, w[0], w[1]])
    }

    /// The apex of cap `cap`'s fan (the skeleton end point) and its boundary vertices in outline
    /// order.
    pub(crate) fn fan_boundary(&self, cap: usize) -> (u32, &[u32]) {
        let apex = if cap == 0 {
            0
        } else {
            self.stations.saturating_sub(1) as u32
        };
        (apex, &self.fans[cap])
    }

    /// The vertex indices of the outline polygon, in the order of [`Outline`](crate::Outline):
    /// envelope 1, end cap, envelope 2 reversed, start cap. The triangles' boundaries sum to
    /// exactly this closed chain (inner edges cancel), so the outline's winding number at a point
    /// is the sum of the triangles' windings there.
    pub fn outline_indices(&self) -> Vec<u32> {
        let n = self.stations as u32;
        let inner = |fan: &[u32]| {
            fan.get(1..fan.len().saturating_sub(1))
                .unwrap_or(&[])
                .to_vec()
        };
        let mut out =
            Vec::with_capacity(2 * self.stations + self.fans[0].len() + self.fans[1].len());
        out.extend(n..2 * n);
        out.extend(inner(&self.fans[1]));
        out.extend((2 * n..3 * n).rev());
        out.extend(inner(&self.fans[0]));
        out
    }

    pub fn position(&self, index: u32) -> Point {
        self.vertices[index as usize].position
    }

    /// Twice the signed area of a triangle: positive in the outline's orientation.
    pub fn signed_double_area(&self, triangle: [u32; 3]) -> f64 {
        let [a, b, c] = triangle.map(|i| self.position(i));
        (b - a).cross(c - a)
    }

    /// The paper's area: `Σ |(b − a) × (c − a)| / 2` over all triangles. It counts overlapping
    /// triangles more than once; see [`StrokeGeometry::painted_area`](crate::StrokeGeometry).
    pub fn area(&self) -> f64 {
        0.5 * self
            .triangles
            .iter()
            .map(|&t| self.signed_double_area(t).abs())
            .sum::<f64>()
    }

    /// Whether any triangle is inverted by more than `slack` (in doubled square pixels).
    pub fn has_inverted_triangle(&self, slack: f64) -> bool {
        self.triangles
            .iter()
            .any(|&t| self.signed_double_area(t) < -slack)
    }
}
