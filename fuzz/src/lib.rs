//! Structured inputs for the fuzz targets: scenes built from `arbitrary` data with bounded
//! counts and finite coordinates, so the fuzzer spends its time in the geometry rather than in
//! the reader's rejections.

use arbitrary::{Arbitrary, Result, Unstructured};
use xbsc::{Canvas, Cap, Caps, Color, ColorMode, ControlPoint, OutlineMode, Scene, Stroke};

/// At most this many strokes in a scene, and this many control points beyond `degree + 1`.
pub const MAX_STROKES: usize = 3;
pub const MAX_EXTRA_POINTS: usize = 6;

/// A coordinate: a small grid (so that coincident and collinear points are common) or, rarely,
/// anything within the format's range.
fn coordinate(u: &mut Unstructured) -> Result<f64> {
    Ok(match u.int_in_range(0u8..=15)? {
        0 => u.int_in_range(-1_000_000i32..=1_000_000)? as f64,
        1 => f64::from(u.int_in_range(-40_000i32..=40_000)?) / 64.0,
        _ => f64::from(u.int_in_range(-8i32..=24)?) * 16.0,
    })
}

fn radius(u: &mut Unstructured) -> Result<f64> {
    Ok(match u.int_in_range(0u8..=15)? {
        0 => 0.0,
        1 => f64::from(u.int_in_range(0u32..=100_000)?),
        2 => f64::from(u.int_in_range(0u32..=1000)?) / 1000.0,
        _ => f64::from(u.int_in_range(0u32..=80)?),
    })
}

fn color(u: &mut Unstructured) -> Result<Color> {
    let [r, g, b, a]: [u8; 4] = u.arbitrary()?;
    // Mostly opaque, as most scenes are.
    Ok(Color::rgba(r, g, b, if a < 200 { 255 } else { a }))
}

fn cap(u: &mut Unstructured) -> Result<Cap> {
    Ok(match u.int_in_range(0u8..=3)? {
        0 => Cap::Round,
        1 => Cap::Flat,
        2 => Cap::Point {
            length: f64::from(u.int_in_range(1u32..=10_000)?) / 100.0,
        },
        _ => {
            let count = u.int_in_range(1usize..=6)?;
            let mut points = Vec::with_capacity(count);
            for _ in 0..count {
                let [a, b]: [i16; 2] = u.arbitrary()?;
                points.push([f64::from(a) / 328.0, f64::from(b) / 328.0]);
            }
            Cap::Custom { points }
        }
    })
}

fn stroke(u: &mut Unstructured, index: usize) -> Result<Stroke> {
    let degree = u.int_in_range(1usize..=5)?;
    let count = degree + 1 + u.int_in_range(0..=MAX_EXTRA_POINTS)?;
    let mut points: Vec<ControlPoint> = Vec::with_capacity(count);
    for _ in 0..count {
        // Often a copy of the previous position: runs of coincident points and dots.
        let (x, y) = match points.last() {
            Some(last) if u.ratio(1u8, 3)? => (last.x, last.y),
            _ => (coordinate(u)?, coordinate(u)?),
        };
        points.push(ControlPoint {
            x,
            y,
            r: [radius(u)?, radius(u)?],
            color: [color(u)?, color(u)?],
            outer: [
                u.ratio(1u8, 4)?.then(|| color(u)).transpose()?,
                u.ratio(1u8, 4)?.then(|| color(u)).transpose()?,
            ],
        });
    }
    Ok(Stroke {
        id: format!("s{index}"),
        degree,
        color_mode: if u.arbitrary()? {
            ColorMode::Radial
        } else {
            ColorMode::Linear
        },
        outline_mode: if u.ratio(1u8, 4)? {
            OutlineMode::Offset
        } else {
            OutlineMode::Exact
        },
        caps: Caps {
            start: cap(u)?,
            end: cap(u)?,
        },
        points,
        // A marking inside an earlier stroke, sometimes.
        parent: match index {
            0 => None,
            _ if u.ratio(1u8, 3)? => Some(format!("s{}", u.int_in_range(0..=index - 1)?)),
            _ => None,
        },
    })
}

/// A scene the reader would accept: it passes [`Scene::validate`].
#[derive(Debug)]
pub struct FuzzScene(pub Scene);

impl<'a> Arbitrary<'a> for FuzzScene {
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        let count = u.int_in_range(1..=MAX_STROKES)?;
        let strokes = (0..count)
            .map(|index| stroke(u, index))
            .collect::<Result<Vec<_>>>()?;
        let scene = Scene {
            canvas: Canvas {
                width: f64::from(u.int_in_range(1u32..=256)?),
                height: f64::from(u.int_in_range(1u32..=256)?),
                background: color(u)?,
                diffusion: if u.arbitrary()? {
                    xbsc::DiffusionExtent::Canvas
                } else {
                    xbsc::DiffusionExtent::Strokes
                },
            },
            strokes,
            animation: None,
        };
        // The generator stays inside the format; a scene it gets wrong is its bug.
        if let Err(errors) = scene.validate() {
            panic!("the generator made an invalid scene:\n{errors}\n{scene:?}");
        }
        Ok(FuzzScene(scene))
    }
}

/// The properties every stroke's geometry must have: finite outline and mesh, finite areas,
/// the painted area at most the mesh's triangle sum (a union covers each point once).
pub fn check_geometry(scene: &Scene) {
    let options = xbsc::GeometryOptions::tolerance(0.25);
    for stroke in &scene.strokes {
        let geometry = xbsc::StrokeGeometry::new(stroke, &options);
        assert!(geometry.outline.vertices.len() >= 3, "{stroke:?}");
        for vertex in &geometry.outline.vertices {
            let p = vertex.position;
            assert!(p.x.is_finite() && p.y.is_finite(), "{stroke:?}");
        }
        for vertex in &geometry.mesh.vertices {
            assert!(vertex.position.x.is_finite() && vertex.position.y.is_finite());
        }
        let mesh_area = geometry.mesh_area();
        let painted = geometry.painted_area();
        assert!(mesh_area.is_finite() && mesh_area >= 0.0, "{stroke:?}");
        assert!(painted.is_finite() && painted >= 0.0, "{stroke:?}");
        let slack = 1e-6 * (1.0 + mesh_area);
        assert!(
            painted <= mesh_area + slack,
            "painted area {painted} above the mesh area {mesh_area}: {stroke:?}"
        );
        // The fast call gives the same value as the geometry.
        let fast = xbsc::painted_area(stroke, options.tolerance);
        assert!((fast - painted).abs() <= slack, "{fast} against {painted}");
    }
}
