//! Freehand fitting: one pen stroke (a wave about 2,400 px long, pressure and tilt varying,
//! 0.3 px of noise) sampled 200, 1,000 and 10,000 times, fitted at the default 1 px tolerance.
//! Before timing, each case prints its control points per 100 px of stroke.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use xbsc::deform::rng::SplitMix64;
use xbsc::fit::{fit_stroke, preview_stroke, FitOptions, Sample};

fn samples(count: usize) -> Vec<Sample> {
    let mut rng = SplitMix64::new(11);
    (0..count)
        .map(|i| {
            let f = i as f64 / (count - 1) as f64;
            let x = 50.0 + 1800.0 * f;
            let y = 400.0 + 150.0 * (f * 9.0).sin() + 60.0 * (f * 23.0).cos();
            let noise = |rng: &mut SplitMix64| (rng.next_f64() - 0.5) * 0.6;
            Sample::new(x + noise(&mut rng), y + noise(&mut rng))
                .with_pressure(0.5 + 0.4 * (f * 13.0).sin())
                .with_tilt(30.0 * (f * 5.0).cos(), -20.0)
                .with_time(f * 3000.0)
        })
        .collect()
}

/// The length of the fitted skeleton (the samples' own polyline is longer by their noise).
fn length(stroke: &xbsc::Stroke) -> f64 {
    let skeleton = xbsc::Skeleton::new(stroke);
    let n = 10_000;
    (0..n)
        .map(|k| {
            let (a, b) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
            (skeleton.point(b) - skeleton.point(a)).hypot()
        })
        .sum()
}

fn fit(c: &mut Criterion) {
    let options = FitOptions::DEFAULT.with_width(2.0, 16.0);
    let mut group = c.benchmark_group("fit");
    for count in [200, 1_000, 10_000] {
        let input = samples(count);
        let result = fit_stroke(&input, &options).expect("the stroke fits");
        let length = length(&result.stroke);
        eprintln!(
            "fit {count} samples: {} control points over {length:.0} px = {:.2} per 100 px; max error {:.3} px, radius error {:.3} px",
            result.stats.control_points,
            100.0 * result.stats.control_points as f64 / length,
            result.stats.max_error_px,
            result.stats.max_radius_error_px,
        );
        group.bench_with_input(BenchmarkId::new("fit_stroke", count), &input, |b, input| {
            b.iter(|| fit_stroke(black_box(input), &options))
        });
    }
    let input = samples(1_000);
    group.bench_function("preview_stroke/1000", |b| {
        b.iter(|| preview_stroke(black_box(&input), &options))
    });
    group.finish();
}

criterion_group!(benches, fit);
criterion_main!(benches);
