//! Diffusion-curve XML files, the format of Orzan, Bousseau, Winnemöller, Barla, Thollot and
//! Salesin, "Diffusion Curves: A Vector Representation for Smooth-Shaded Images" (SIGGRAPH
//! 2008), as in their sample scenes.
//!
//! ```xml
//! <curve_set image_width="512" image_height="512" nb_curves="1">
//!  <curve nb_control_points="4" nb_left_colors="2" nb_right_colors="1">
//!   <control_points_set>
//!    <control_point x="10" y="20"/> ... (3k + 1 points: k cubic Bézier segments)
//!   </control_points_set>
//!   <left_colors_set>
//!    <left_color R="0" G="0" B="255" globalID="0"/> ...
//!   </left_colors_set>
//!   <right_colors_set> <right_color .../> ... </right_colors_set>
//!   <blur_points_set> ... </blur_points_set>
//!  </curve>
//! </curve_set>
//! ```
//!
//! Conventions, as public readers of these files take them (checked against the pictures: the
//! ladybug comes out red with black spots):
//! - the attribute `x` is the **row** (vertical, down) and `y` the **column**;
//! - the attribute `B` is **red** and `R` is **blue** (`G` is green), 0 to 255;
//! - a colour's position along its curve is its `globalID` divided by the largest `globalID`
//!   of its set, measured in the curve's parameter: segment `s` of `k` covers `[s/k, (s+1)/k]`.
//!   Between two positions the colour is interpolated linearly; before the first and after the
//!   last it is held;
//! - left and right are as seen on screen walking from the first control point to the last
//!   (see [`xbsc_diffuse::Constraints::draw_polyline`]).
//!
//! The blur attributes (`blur_points_set`) are read over and ignored: the image is the pure
//! diffusion, without Orzan's blur pass. A curve whose last control point is its first is drawn
//! closed.

use crate::{Image, RenderError};
use std::fmt;
use xbsc_diffuse::{Constraints, DiffuseError, SolveOptions, SolveStats};

/// Output pixels between two samples of a Bézier segment when it is flattened to a polyline.
pub const SAMPLE_SPACING: f64 = 0.5;

/// A parsed diffusion-curve file.
#[derive(Clone, Debug, PartialEq)]
pub struct DiffusionCurves {
    /// The canvas size the coordinates refer to (`image_width`, `image_height`).
    pub image_width: f64,
    pub image_height: f64,
    pub curves: Vec<DiffusionCurve>,
}

/// One curve: a piecewise cubic Bézier with colours on its two sides.
#[derive(Clone, Debug, PartialEq)]
pub struct DiffusionCurve {
    /// Control points as `(column, row)` in canvas pixels (the file's `(y, x)`), `3k + 1` of
    /// them.
    pub control_points: Vec<(f64, f64)>,
    /// Left side colour stops, sorted by position (stable: equal positions keep file order).
    pub left: Vec<ColourStop>,
    pub right: Vec<ColourStop>,
    /// The 1-based line of the `<curve>` element, for messages.
    pub line: u32,
}

/// A colour at a position along a curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColourStop {
    /// In `0..=1` along the curve's parameter.
    pub position: f64,
    /// Red, green, blue in `0..=1`.
    pub rgb: [f32; 3],
}

/// Why a diffusion-curve file could not be read: the line (1-based, when known) and what is
/// wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct OrzanError {
    pub line: Option<u32>,
    pub message: String,
}

impl fmt::Display for OrzanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "line {line}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for OrzanError {}

impl From<DiffuseError> for OrzanError {
    fn from(error: DiffuseError) -> Self {
        OrzanError {
            line: None,
            message: error.to_string(),
        }
    }
}

/// Parses a diffusion-curve file. Malformed XML, a wrong root element, missing or non-numeric
/// attributes, a control point count that is not `3k + 1` (at least 4), and counts that do not
/// match their `nb_*` attribute are errors naming the line.
pub fn parse(xml: &str) -> Result<DiffusionCurves, OrzanError> {
    // The files start with `<!DOCTYPE CurveSetXML>`, a DTD without declarations.
    let parsing = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..roxmltree::ParsingOptions::default()
    };
    let document =
        roxmltree::Document::parse_with_options(xml, parsing).map_err(|error| OrzanError {
            line: Some(error.pos().row),
            message: format!("not well-formed XML: {error}"),
        })?;
    let fail = |node: roxmltree::Node, message: String| fail(&document, node, message);
    let number = |node: roxmltree::Node, name: &str| -> Result<f64, OrzanError> {
        let text = node.attribute(name).ok_or_else(|| {
            fail(
                node,
                format!("<{}> has no attribute {name}", node.tag_name().name()),
            )
        })?;
        let value: f64 = text.trim().parse().map_err(|_| {
            fail(
                node,
                format!(
                    "<{}> attribute {name}=\"{}\" is not a number",
                    node.tag_name().name(),
                    xbsc::scene::echo(text)
                ),
            )
        })?;
        if value.is_finite() {
            Ok(value)
        } else {
            Err(fail(
                node,
                format!(
                    "<{}> attribute {name}=\"{}\" is not finite",
                    node.tag_name().name(),
                    xbsc::scene::echo(text)
                ),
            ))
        }
    };
    let check_count =
        |node: roxmltree::Node, name: &str, actual: usize| -> Result<(), OrzanError> {
            if node.attribute(name).is_none() {
                return Ok(());
            }
            let stated = number(node, name)?;
            if stated == actual as f64 {
                Ok(())
            } else {
                Err(fail(
                    node,
                    format!(
                        "<{}> says {name}=\"{stated}\" but has {actual}",
                        node.tag_name().name()
                    ),
                ))
            }
        };
    let only = |parent, name| only(&document, parent, name);

    let root = document.root_element();
    if root.tag_name().name() != "curve_set" {
        return Err(fail(
            root,
            format!(
                "the root element is <{}>, expected <curve_set>",
                root.tag_name().name()
            ),
        ));
    }
    let image_width = number(root, "image_width")?;
    let image_height = number(root, "image_height")?;
    if !(image_width > 0.0 && image_height > 0.0) {
        return Err(fail(
            root,
            format!("image size {image_width} x {image_height} must be positive"),
        ));
    }
    let curve_nodes = elements(root, "curve");
    check_count(root, "nb_curves", curve_nodes.len())?;

    let mut curves = Vec::with_capacity(curve_nodes.len());
    let mut offsets = Vec::with_capacity(curve_nodes.len());
    for curve in curve_nodes {
        let points_node = only(curve, "control_points_set")?;
        let point_nodes = elements(points_node, "control_point");
        check_count(curve, "nb_control_points", point_nodes.len())?;
        if point_nodes.len() < 4 || point_nodes.len() % 3 != 1 {
            return Err(fail(
                points_node,
                format!(
                    "{} control points: a piecewise cubic Bézier needs 3k + 1 (4, 7, 10, ...)",
                    point_nodes.len()
                ),
            ));
        }
        let control_points = point_nodes
            .iter()
            .map(|&point| Ok((number(point, "y")?, number(point, "x")?)))
            .collect::<Result<Vec<_>, OrzanError>>()?;
        let mut sides = Vec::with_capacity(2);
        for (set_name, colour_name, count_name) in [
            ("left_colors_set", "left_color", "nb_left_colors"),
            ("right_colors_set", "right_color", "nb_right_colors"),
        ] {
            let set = only(curve, set_name)?;
            let colour_nodes = elements(set, colour_name);
            check_count(curve, count_name, colour_nodes.len())?;
            let mut raw = Vec::with_capacity(colour_nodes.len());
            for &node in &colour_nodes {
                let channel = |name: &str| -> Result<f32, OrzanError> {
                    let value = number(node, name)?;
                    if (0.0..=255.0).contains(&value) {
                        Ok((value / 255.0) as f32)
                    } else {
                        Err(fail(
                            node,
                            format!("<{colour_name}> {name}=\"{value}\" is outside 0..255"),
                        ))
                    }
                };
                // The file's B is red and its R blue.
                let rgb = [channel("B")?, channel("G")?, channel("R")?];
                let id = number(node, "globalID")?;
                if id < 0.0 {
                    return Err(fail(
                        node,
                        format!("<{colour_name}> globalID=\"{id}\" is negative"),
                    ));
                }
                raw.push((id, rgb));
            }
            let largest = raw.iter().map(|&(id, _)| id).fold(0.0f64, f64::max);
            let mut stops: Vec<ColourStop> = raw
                .into_iter()
                .map(|(id, rgb)| ColourStop {
                    position: if largest > 0.0 { id / largest } else { 0.0 },
                    rgb,
                })
                .collect();
            stops.sort_by(|a, b| a.position.total_cmp(&b.position));
            sides.push(stops);
        }
        let right = sides.pop().unwrap_or_default();
        let left = sides.pop().unwrap_or_default();
        curves.push(DiffusionCurve {
            control_points,
            left,
            right,
            // Filled in below, for all curves in one pass.
            line: 0,
        });
        offsets.push(curve.range().start);
    }
    for (curve, line) in curves.iter_mut().zip(lines_at(xml, &offsets)) {
        curve.line = line;
    }
    Ok(DiffusionCurves {
        image_width,
        image_height,
        curves,
    })
}

impl DiffusionCurves {
    /// The output size for `width` pixels across, keeping the aspect ratio (height at least 1).
    pub fn output_size(&self, width: u32) -> (u32, u32) {
        let height = (f64::from(width) * self.image_height / self.image_width).round();
        (width, height.clamp(1.0, f64::from(u32::MAX)) as u32)
    }

    /// The fixed pixels of the curves scaled to `width` pixels across (see
    /// [`DiffusionCurves::output_size`]), 3 channels: each Bézier segment is flattened to a
    /// polyline with samples at most [`SAMPLE_SPACING`] output pixels apart along its control
    /// polygon, and drawn with its side colours by [`Constraints::draw_polyline`].
    pub fn constraints(&self, width: u32) -> Result<Constraints, OrzanError> {
        let (width, height) = self.output_size(width);
        let mut constraints = Constraints::new(width, height, 3)?;
        let scale = f64::from(width) / self.image_width;
        for curve in &self.curves {
            let (points, left, right) = curve.polyline(scale);
            let closed = curve.control_points.first() == curve.control_points.last();
            constraints.draw_polyline(&points, &left, &right, closed);
        }
        Ok(constraints)
    }

    /// Diffuses the curves at `width` pixels across: an opaque RGBA8 image and the solver's
    /// statistics.
    pub fn render(
        &self,
        width: u32,
        options: &SolveOptions,
    ) -> Result<(Image, SolveStats), RenderError> {
        let constraints = self.constraints(width)?;
        let (width, height) = (constraints.width(), constraints.height());
        let mut pixels =
            crate::image::try_filled(constraints.grid().pixel_count() * 4, 0u8, "the picture")?;
        // Solved over the constraints' own values (their curve claims are dropped first), the
        // picture written straight into its bytes.
        let stats = xbsc_diffuse::solve_owned_to_rgba8(constraints, options, &mut pixels)?;
        Ok((Image::from_rgba(width, height, pixels)?, stats))
    }
}

impl DiffusionCurve {
    /// The number of cubic segments.
    pub fn segment_count(&self) -> usize {
        self.control_points.len() / 3
    }

    /// The curve flattened to output pixels (`scale` output pixels per canvas pixel), with the
    /// two side colours at every vertex.
    #[allow(clippy::type_complexity)]
    pub fn polyline(
        &self,
        scale: f64,
    ) -> (
        Vec<(f64, f64)>,
        Vec<Option<[f32; 4]>>,
        Vec<Option<[f32; 4]>>,
    ) {
        let segments = self.segment_count();
        let mut points = Vec::new();
        let mut parameters = Vec::new();
        for s in 0..segments {
            let p: [(f64, f64); 4] = std::array::from_fn(|i| {
                let (x, y) = self.control_points[3 * s + i];
                (x * scale, y * scale)
            });
            let polygon: f64 = p
                .windows(2)
                .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
                .sum();
            let samples = ((polygon / SAMPLE_SPACING).ceil() as usize).clamp(1, 100_000);
            let first = if s == 0 { 0 } else { 1 };
            for i in first..=samples {
                let t = i as f64 / samples as f64;
                points.push(cubic_bezier(&p, t));
                parameters.push((s as f64 + t) / segments as f64);
            }
        }
        let colour =
            |stops: &[ColourStop], t: f64| colour_at(stops, t).map(|[r, g, b]| [r, g, b, 1.0]);
        let left = parameters.iter().map(|&t| colour(&self.left, t)).collect();
        let right = parameters.iter().map(|&t| colour(&self.right, t)).collect();
        (points, left, right)
    }
}

/// The 1-based line of each byte offset in `offsets` (ascending, as nodes in document order
/// are), in one pass over the text: roxmltree's own lookup scans from the start each time,
/// which made reading n curves cost n² / 2.
fn lines_at(text: &str, offsets: &[usize]) -> Vec<u32> {
    let bytes = text.as_bytes();
    let (mut line, mut scanned) = (1u32, 0usize);
    offsets
        .iter()
        .map(|&offset| {
            let offset = offset.clamp(scanned, bytes.len());
            let newlines = bytes[scanned..offset]
                .iter()
                .filter(|&&b| b == b'\n')
                .count();
            line = line.saturating_add(u32::try_from(newlines).unwrap_or(u32::MAX));
            scanned = offset;
            line
        })
        .collect()
}

/// The line of `node`, for the one error reported (a scan of the text up to it).
fn line_of(document: &roxmltree::Document, node: roxmltree::Node) -> u32 {
    document.text_pos_at(node.range().start).row
}

fn fail(document: &roxmltree::Document, node: roxmltree::Node, message: String) -> OrzanError {
    OrzanError {
        line: Some(line_of(document, node)),
        message,
    }
}

/// The child elements of `node` named `name`.
fn elements<'a, 'input>(
    node: roxmltree::Node<'a, 'input>,
    name: &str,
) -> Vec<roxmltree::Node<'a, 'input>> {
    node.children()
        .filter(|child| child.is_element() && child.tag_name().name() == name)
        .collect()
}

/// The one child element of `parent` named `name`.
fn only<'a, 'input>(
    document: &roxmltree::Document,
    parent: roxmltree::Node<'a, 'input>,
    name: &str,
) -> Result<roxmltree::Node<'a, 'input>, OrzanError> {
    let found = elements(parent, name);
    match found.as_slice() {
        [one] => Ok(*one),
        [] => Err(fail(
            document,
            parent,
            format!("<{}> has no <{name}>", parent.tag_name().name()),
        )),
        [_, second, ..] => Err(fail(
            document,
            *second,
            format!("<{}> has more than one <{name}>", parent.tag_name().name()),
        )),
    }
}

/// The colour of `stops` at `position`: linear between neighbouring stops, held beyond the ends,
/// `None` without stops.
pub fn colour_at(stops: &[ColourStop], position: f64) -> Option<[f32; 3]> {
    let first = stops.first()?;
    if position <= first.position {
        return Some(first.rgb);
    }
    // The last stop at or before `position`, and the one after it.
    let after = stops.partition_point(|stop| stop.position <= position);
    if after == stops.len() {
        return stops.last().map(|stop| stop.rgb);
    }
    let (a, b) = (stops[after - 1], stops[after]);
    let t = ((position - a.position) / (b.position - a.position)) as f32;
    Some(std::array::from_fn(|k| {
        a.rgb[k] + (b.rgb[k] - a.rgb[k]) * t
    }))
}

/// The cubic Bézier `sum_i B_i^3(t) p_i`.
fn cubic_bezier(p: &[(f64, f64); 4], t: f64) -> (f64, f64) {
    let u = 1.0 - t;
    let (b0, b1, b2, b3) = (u * u * u, 3.0 * u * u * t, 3.0 * u * t * t, t * t * t);
    (
        b0 * p[0].0 + b1 * p[1].0 + b2 * p[2].0 + b3 * p[3].0,
        b0 * p[0].1 + b1 * p[1].1 + b2 * p[2].1 + b3 * p[3].1,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_counted_in_one_pass_as_roxmltree_counts_them() {
        let xml = "<curve_set image_width=\"4\" image_height=\"4\">\n<a/>\n\n<b/><c/>\n<d/>\n</curve_set>";
        let document = roxmltree::Document::parse(xml).unwrap();
        let nodes: Vec<_> = document
            .root_element()
            .children()
            .filter(|n| n.is_element())
            .collect();
        let offsets: Vec<usize> = nodes.iter().map(|n| n.range().start).collect();
        let expected: Vec<u32> = nodes.iter().map(|&n| line_of(&document, n)).collect();
        assert_eq!(expected, [2, 4, 4, 5]);
        assert_eq!(lines_at(xml, &offsets), expected);
    }
}
