//! All the geometry of one stroke, and the two areas.
//!
//! * [`StrokeGeometry::mesh_area`]: the paper's area, `Σ |cross| / 2` over the mesh triangles.
//!   Overlapping triangles (a folded envelope, a stroke crossing itself) count more than once.
//! * [`StrokeGeometry::painted_area`]: the area of the painted region, every covered point once
//!   (see [`Region`]). The two agree when nothing folds or overlaps; otherwise the painted
//!   area is smaller.

use std::sync::OnceLock;

use kurbo::Point;

use crate::envelope::Side;
use crate::mesh::Mesh;
use crate::outline::Outline;
use crate::region::Region;
use crate::scene::Stroke;
use crate::skeleton::Skeleton;
use crate::tessellation::Tessellation;

/// Options for building a stroke's geometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeometryOptions {
    /// The largest distance, in canvas pixels, between a flattened curve and the exact one
    /// (chord deviation). Default 0.1 px; halving it multiplies the sample count by about 1.4.
    /// NaN or non-positive values read as the default, values below
    /// [`MIN_TOLERANCE`](crate::tessellation::MIN_TOLERANCE) are raised to it.
    pub tolerance: f64,
}

impl GeometryOptions {
    pub const DEFAULT: GeometryOptions = GeometryOptions { tolerance: 0.1 };

    /// Options with this tolerance, in pixels.
    pub fn tolerance(tolerance: f64) -> GeometryOptions {
        GeometryOptions { tolerance }
    }

    pub fn with_tolerance(self, tolerance: f64) -> GeometryOptions {
        GeometryOptions { tolerance }
    }
}

impl Default for GeometryOptions {
    fn default() -> Self {
        GeometryOptions::DEFAULT
    }
}

/// How many samples [`StrokeGeometry::samples`] gives when the caller names no count (the
/// default of `xbsc geometry --samples`).
pub const DEFAULT_SAMPLES: usize = 11;
/// The most samples a stroke may be asked for, which keeps a geometry listing to a few hundred
/// megabytes.
pub const MAX_SAMPLES: usize = 1_000_000;

/// A point of the skeleton and the two envelope points at the same parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeometrySample {
    pub t: f64,
    pub skeleton: Point,
    /// Side 1's envelope point (on the left, walking the stroke on screen).
    pub left: Point,
    /// Side 2's envelope point.
    pub right: Point,
}

/// The `i`-th of `count` parameters spread evenly over `[start, end]`, the last exactly `end`.
pub fn sample_parameter(start: f64, end: f64, i: usize, count: usize) -> f64 {
    if i + 1 == count {
        end
    } else {
        start + (end - start) * (i as f64 / (count - 1) as f64)
    }
}

/// The skeleton, outline, mesh and painted region of one stroke.
#[derive(Clone, Debug)]
pub struct StrokeGeometry {
    pub skeleton: Skeleton,
    /// The samples the outline and the mesh share.
    pub tessellation: Tessellation,
    pub outline: Outline,
    pub mesh: Mesh,
    /// Computed on first use: the boolean union is the one expensive step.
    region: OnceLock<Region>,
}

impl StrokeGeometry {
    /// The geometry of a validated stroke (any stroke: see [`Skeleton::new`] for how invalid
    /// input is read), envelopes in the stroke's outline mode.
    pub fn new(stroke: &Stroke, options: &GeometryOptions) -> StrokeGeometry {
        StrokeGeometry::from_skeleton(Skeleton::new(stroke), options)
    }

    pub fn from_skeleton(skeleton: Skeleton, options: &GeometryOptions) -> StrokeGeometry {
        let tessellation = Tessellation::new(&skeleton, options.tolerance, skeleton.outline_mode());
        let outline = Outline::new(&skeleton, &tessellation);
        let mesh = Mesh::new(&tessellation);
        StrokeGeometry {
            skeleton,
            tessellation,
            outline,
            mesh,
            region: OnceLock::new(),
        }
    }

    /// `count` samples (at least 2) spaced evenly in the parameter over the whole knot domain,
    /// both ends included, envelopes in the stroke's outline mode: what `xbsc geometry` lists.
    pub fn samples(&self, count: usize) -> impl ExactSizeIterator<Item = GeometrySample> + '_ {
        let skeleton = &self.skeleton;
        let mode = skeleton.outline_mode();
        let (start, end) = skeleton.domain();
        (0..count).map(move |i| {
            let t = sample_parameter(start, end, i, count);
            GeometrySample {
                t,
                skeleton: skeleton.point(t),
                left: skeleton.envelope_point(t, Side::One, mode),
                right: skeleton.envelope_point(t, Side::Two, mode),
            }
        })
    }

    /// The mesh's triangles as their corner positions, in the mesh's order.
    pub fn mesh_triangles(&self) -> impl ExactSizeIterator<Item = [Point; 3]> + '_ {
        self.mesh
            .triangles
            .iter()
            .map(|triangle| triangle.map(|index| self.mesh.position(index)))
    }

    /// The bounding box of the mesh's triangles of non-zero area, which is that of the painted
    /// region (their union) without building it; `None` when no triangle has an area.
    pub fn mesh_bounds(&self) -> Option<kurbo::Rect> {
        self.mesh
            .triangles
            .iter()
            .filter(|&&triangle| self.mesh.signed_double_area(triangle) != 0.0)
            .flat_map(|triangle| triangle.map(|index| self.mesh.position(index)))
            .map(|p| kurbo::Rect::from_points(p, p))
            .reduce(|a, b| a.union(b))
    }

    /// The paper's triangle-sum area (see the module docs), in square pixels.
    pub fn mesh_area(&self) -> f64 {
        self.mesh.area()
    }

    /// The area of the painted region, in square pixels.
    pub fn painted_area(&self) -> f64 {
        self.region().area
    }

    /// The painted region.
    pub fn region(&self) -> &Region {
        self.region.get_or_init(|| Region::new(&self.mesh))
    }

    /// The painted region's closed contours, to fill with the non-zero rule: outer boundaries
    /// with positive shoelace area (interior on the right on screen), holes negative.
    pub fn region_contours(&self) -> Vec<Vec<Point>> {
        self.region().contours.clone()
    }

    /// The outline as SVG path data.
    pub fn outline_svg_path(&self) -> String {
        self.outline.to_svg()
    }

    /// The painted region as a path of polygons, one closed subpath per contour.
    pub fn region_path(&self) -> kurbo::BezPath {
        let mut path = kurbo::BezPath::new();
        for contour in &self.region().contours {
            let mut points = contour.iter();
            if let Some(&first) = points.next() {
                path.move_to(first);
                points.for_each(|&p| path.line_to(p));
                path.close_path();
            }
        }
        path
    }

    /// The painted region as SVG path data, one closed subpath per contour.
    pub fn region_svg_path(&self) -> String {
        self.region_path().to_svg()
    }
}

/// The painted area of `stroke` at `tolerance` pixels, without colours or contours: the fast
/// call for the deformation loop. Every flattened curve is within `tolerance` of the exact one,
/// so the area is off by at most about `tolerance` times the outline's length (from below on
/// convex parts); a coarser tolerance such as 0.5 px is about twice as fast as 0.1 px. The
/// value is deterministic, so comparing areas computed at the same tolerance is exact.
pub fn painted_area(stroke: &Stroke, tolerance: f64) -> f64 {
    let skeleton = Skeleton::new(stroke);
    let tessellation = Tessellation::new(&skeleton, tolerance, skeleton.outline_mode());
    Region::area_of(&Mesh::new(&tessellation))
}

/// The painted area of `stroke` at `tolerance` pixels, as [`painted_area`], and, where it
/// takes the boolean union, its first-order change toward `moved` (the same stroke with other
/// radii): the change of the painted area of `stroke`'s samples as they move to where the same
/// parameters lie on `moved` ([`Region::area_and_rate`]). `None` for the change on the fast
/// path and where the two are sampled at different parameters. The exact deformation solver
/// steps by it.
pub fn painted_area_and_rate(
    stroke: &Stroke,
    moved: &Stroke,
    tolerance: f64,
) -> (f64, Option<f64>) {
    let tessellate = |stroke: &Stroke| {
        let skeleton = Skeleton::new(stroke);
        Tessellation::new(&skeleton, tolerance, skeleton.outline_mode())
    };
    let samples = tessellate(stroke);
    Region::area_and_rate(&Mesh::new(&samples), || {
        let other = tessellate(moved);
        samples.same_samples(&other).then(|| Mesh::new(&other))
    })
}

/// The paper's triangle-sum area of `stroke` at `tolerance` pixels.
pub fn mesh_area(stroke: &Stroke, tolerance: f64) -> f64 {
    let skeleton = Skeleton::new(stroke);
    let tessellation = Tessellation::new(&skeleton, tolerance, skeleton.outline_mode());
    Mesh::new(&tessellation).area()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_parameters_cover_the_domain_evenly_with_both_ends_exact() {
        let ts: Vec<f64> = (0..5).map(|i| sample_parameter(0.0, 1.0, i, 5)).collect();
        assert_eq!(ts, [0.0, 0.25, 0.5, 0.75, 1.0]);
        // Rounding never moves the last sample off the end.
        assert_eq!(sample_parameter(0.1, 0.7, 2, 3), 0.7);
        assert_eq!(sample_parameter(0.1, 0.7, 0, 3), 0.1);
    }
}
