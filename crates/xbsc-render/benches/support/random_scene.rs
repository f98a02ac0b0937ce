//! Scenes of many small strokes, made from a fixed seed, for the scale benchmarks and the
//! editor's scale measurement (`scripts/random-scene.sh N SEED` writes one as JSON).
//!
//! Each stroke has five control points: the first uniform on the canvas, each next one a step
//! of 10–40 px in a direction that turns by at most ±60° from the last; radii uniform in 2–12
//! px on each side; colours uniform. The same `(count, seed)` gives the same scene everywhere.

use xbsc::deform::rng::SplitMix64;
use xbsc::{
    Canvas, Caps, Color, ColorMode, ControlPoint, DiffusionExtent, OutlineMode, Scene, Stroke,
};

/// The canvas side of every generated scene, in pixels.
pub const CANVAS: f64 = 700.0;

/// `count` random five-point strokes on a 700² white canvas.
pub fn random_scene(count: usize, seed: u64) -> Scene {
    let mut random = Random(SplitMix64::new(seed));
    let side = CANVAS;
    let strokes = (0..count)
        .map(|index| {
            let mut x = random.uniform(0.0, side);
            let mut y = random.uniform(0.0, side);
            let mut heading = random.uniform(0.0, std::f64::consts::TAU);
            let points = (0..5)
                .map(|_| {
                    let point = ControlPoint {
                        x,
                        y,
                        r: [random.uniform(2.0, 12.0), random.uniform(2.0, 12.0)],
                        color: [random.color(), random.color()],
                        outer: [None, None],
                    };
                    let step = random.uniform(10.0, 40.0);
                    heading += random.uniform(-1.0, 1.0) * std::f64::consts::FRAC_PI_3;
                    x = (x + step * heading.cos()).clamp(0.0, side);
                    y = (y + step * heading.sin()).clamp(0.0, side);
                    point
                })
                .collect();
            Stroke {
                id: format!("s{index}"),
                degree: 3,
                color_mode: ColorMode::Linear,
                outline_mode: OutlineMode::Exact,
                caps: Caps::default(),
                points,
                parent: None,
                hidden: false,
                locked: false,
            }
        })
        .collect();
    Scene {
        canvas: Canvas {
            width: CANVAS,
            height: CANVAS,
            background: Color::WHITE,
            diffusion: DiffusionExtent::Strokes,
        },
        strokes,
        animation: None,
    }
}

/// Uniform numbers and colours from the core's seeded generator.
struct Random(SplitMix64);

impl Random {
    fn uniform(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.0.next_f64()
    }

    fn color(&mut self) -> Color {
        let [r, g, b, ..] = self.0.next_u64().to_le_bytes();
        Color::rgb(r, g, b)
    }
}
