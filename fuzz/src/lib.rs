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
        hidden: u.ratio(1u8, 8)?,
        locked: u.ratio(1u8, 8)?,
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

/// At most this many samples in a fitter input.
pub const MAX_SAMPLES: usize = 400;

/// Input for the freehand fitter: the flat array the editor sends (`x, y, pressure, tiltX,
/// tiltY, time` a sample, NaN for "not given") and the options. Mostly a pen's path (a random
/// walk, with repeats, pauses and jumps, plausible pressure, tilt and time), sometimes any
/// `f64` at all, and the options mostly within their ranges.
#[derive(Debug)]
pub struct FuzzSamples {
    pub flat: Vec<f64>,
    pub options: xbsc::FitOptions,
}

/// An optional number: NaN ("not given") sometimes, else `value`.
fn optional(u: &mut Unstructured, value: f64) -> Result<f64> {
    Ok(if u.ratio(1u8, 8)? { f64::NAN } else { value })
}

/// Any `f64` bit pattern, rarely; else `value`.
fn wild(u: &mut Unstructured, value: f64) -> Result<f64> {
    Ok(if u.ratio(1u8, 64)? {
        f64::from_bits(u.arbitrary()?)
    } else {
        value
    })
}

fn fit_options(u: &mut Unstructured) -> Result<xbsc::FitOptions> {
    let mut options = xbsc::FitOptions::DEFAULT;
    options.tolerance = match u.int_in_range(0u8..=7)? {
        0 => f64::from(u.int_in_range(1u32..=1000)?) / 1000.0,
        1 => f64::from(u.int_in_range(1u32..=1000)?),
        _ => f64::from(u.int_in_range(1u32..=40)?) / 10.0,
    };
    options.degree = u.int_in_range(1usize..=5)?;
    let max = f64::from(u.int_in_range(0u32..=400)?) / 4.0;
    let min = max * f64::from(u.int_in_range(0u8..=4)?) / 4.0;
    options.width = [min, max];
    options.gamma = f64::from(u.int_in_range(1u32..=400)?) / 20.0;
    options.pressure = match u.int_in_range(0u8..=2)? {
        0 => xbsc::PressureMode::Pen,
        1 => xbsc::PressureMode::Speed,
        _ => xbsc::PressureMode::Constant,
    };
    options.taper = u
        .arbitrary::<bool>()?
        .then(|| u.int_in_range(0u32..=200).map(f64::from))
        .transpose()?;
    options.tilt_strength = f64::from(u.int_in_range(0u8..=4)?) / 4.0;
    options.smoothing = 10f64.powi(-i32::from(u.int_in_range(0u8..=6)?));
    // Rarely, any value in one field: the option checks must name it.
    if u.ratio(1u8, 16)? {
        let value = f64::from_bits(u.arbitrary()?);
        match u.int_in_range(0u8..=6)? {
            0 => options.tolerance = value,
            1 => options.degree = u.int_in_range(0usize..=7)?,
            2 => options.width[0] = value,
            3 => options.gamma = value,
            4 => options.taper = Some(value),
            5 => options.tilt_strength = value,
            _ => options.smoothing = value,
        }
    }
    Ok(options)
}

impl<'a> Arbitrary<'a> for FuzzSamples {
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        let options = fit_options(u)?;
        let count = u.int_in_range(1..=MAX_SAMPLES)?;
        let step = match u.int_in_range(0u8..=3)? {
            0 => 0.05,
            1 => 20.0,
            _ => 2.0,
        };
        let mut flat = Vec::with_capacity(count * 6);
        let (mut x, mut y, mut time) = (
            f64::from(u.int_in_range(-100i32..=800)?),
            f64::from(u.int_in_range(-100i32..=800)?),
            0.0,
        );
        let (mut dx, mut dy) = (step, 0.0);
        for _ in 0..count {
            if u.is_empty() {
                break;
            }
            match u.int_in_range(0u8..=31)? {
                // A repeat of the last sample (a pen held still).
                0..=2 => {}
                // A jump, now and then to the edge of the coordinate range.
                3 => {
                    let far = if u.ratio(1u8, 4)? { 1e6 } else { 1000.0 };
                    x = f64::from(u.int_in_range(-1000i32..=1000)?) * far / 1000.0;
                    y = f64::from(u.int_in_range(-1000i32..=1000)?) * far / 1000.0;
                }
                // A turn: the direction changes by up to about a radian a sample.
                _ => {
                    let turn = f64::from(u.int_in_range(-16i8..=16)?) / 16.0;
                    let (s, c) = turn.sin_cos();
                    (dx, dy) = (c * dx - s * dy, s * dx + c * dy);
                    x += dx;
                    y += dy;
                }
            }
            time += f64::from(u.int_in_range(0u8..=40)?);
            let pressure = f64::from(u.int_in_range(0u8..=100)?) / 100.0;
            let tilt_x = f64::from(u.int_in_range(-90i8..=90)?);
            let tilt_y = f64::from(u.int_in_range(-90i8..=90)?);
            for value in [
                x,
                y,
                optional(u, pressure)?,
                optional(u, tilt_x)?,
                optional(u, tilt_y)?,
                optional(u, time)?,
            ] {
                flat.push(wild(u, value)?);
            }
        }
        // Rarely, a length that is no whole number of samples.
        if u.ratio(1u8, 64)? {
            flat.pop();
        }
        Ok(FuzzSamples { flat, options })
    }
}
