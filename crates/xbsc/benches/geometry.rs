//! Geometry benchmarks: building a stroke's outline and both areas, and the fast painted area
//! the deformation loop calls (target: well under 40 µs for an 8-point stroke at 0.5 px).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use xbsc::{
    painted_area, Caps, Color, ColorMode, ControlPoint, GeometryOptions, OutlineMode, Stroke,
    StrokeGeometry,
};

/// A wavy stroke of `count` control points, about 40 px apart, radii 6..18 px.
fn wavy(count: usize) -> Stroke {
    let points = (0..count)
        .map(|i| {
            let x = 20.0 + 40.0 * i as f64;
            let y = 200.0 + 60.0 * (i as f64 * 0.9).sin();
            let r = [
                10.0 + 6.0 * (i as f64 * 0.7).sin(),
                10.0 + 6.0 * (i as f64 * 1.3).cos(),
            ];
            ControlPoint {
                x,
                y,
                r,
                color: [Color::rgb(200, 30, 30), Color::rgb(30, 30, 200)],
                outer: [None, None],
            }
        })
        .collect();
    Stroke {
        id: "bench".into(),
        degree: 3,
        color_mode: ColorMode::Linear,
        outline_mode: OutlineMode::Exact,
        caps: Caps::default(),
        points,
        parent: None,
        hidden: false,
        locked: false,
    }
}

/// A tight U-turn whose inner envelope folds: the boolean-union path.
fn folded() -> Stroke {
    let mut stroke = wavy(4);
    for (point, (x, y)) in
        stroke
            .points
            .iter_mut()
            .zip([(0.0, 0.0), (70.0, 0.0), (70.0, 50.0), (0.0, 50.0)])
    {
        point.x = x;
        point.y = y;
        point.r = [30.0, 30.0];
    }
    stroke
}

fn geometry(c: &mut Criterion) {
    let options = GeometryOptions::DEFAULT;
    for (name, stroke) in [
        ("4 points", wavy(4)),
        ("100 points", wavy(100)),
        ("folded 4 points", folded()),
    ] {
        c.bench_function(&format!("outline + both areas, {name}, 0.1 px"), |b| {
            b.iter(|| {
                let geometry = StrokeGeometry::new(black_box(&stroke), &options);
                black_box((
                    geometry.outline.vertices.len(),
                    geometry.mesh_area(),
                    geometry.painted_area(),
                ))
            })
        });
    }
    for (name, stroke) in [
        ("8 points", wavy(8)),
        ("100 points", wavy(100)),
        ("folded 4 points", folded()),
    ] {
        for tolerance in [0.5, 0.1] {
            c.bench_function(&format!("painted_area, {name}, {tolerance} px"), |b| {
                b.iter(|| painted_area(black_box(&stroke), tolerance))
            });
        }
    }
}

criterion_group!(benches, geometry);
criterion_main!(benches);
