//! Renders of many small strokes (`support/random_scene.rs`: N random five-point strokes,
//! radii 2–12 px, on a 700² canvas, from a fixed seed), at N = 10, 100, 1,000 and 10,000: the
//! time of each stage should grow linearly in N, and a flat render should cost at most about
//! 0.1 ms a stroke beyond its fixed cost. Each line of the summary printed at the end gives the
//! per-stroke cost `(t_N − t_10) / (N − 10)` of a stage.
//!
//! `cargo bench -p xbsc-render --bench scale -- --warm-up-time 1 --measurement-time 3`

#[path = "support/best_of.rs"]
mod best_of;
#[path = "support/random_scene.rs"]
mod random_scene;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::time::Duration;
use xbsc_render::layers::{geometry_options, stroke_layers};
use xbsc_render::{render_rgba, RenderMode, RenderOptions, Viewport};

/// One stage of a render, timed on a whole scene.
type Stage<'a> = dyn Fn(&xbsc::Scene) + 'a;

const COUNTS: [usize; 4] = [10, 100, 1_000, 10_000];
const SEED: u64 = 1;

fn scale(c: &mut Criterion) {
    let options = RenderOptions::DEFAULT;
    let scenes: Vec<_> = COUNTS
        .iter()
        .map(|&n| (n, random_scene::random_scene(n, SEED)))
        .collect();
    let viewport = Viewport::new(random_scene::CANVAS, random_scene::CANVAS, options.size)
        .expect("a 700² canvas is a valid size");
    let geometry = geometry_options(&viewport, options.tolerance);

    let mut group = c.benchmark_group("scale");
    group.sample_size(10);
    for (n, scene) in &scenes {
        group.bench_with_input(BenchmarkId::new("geometry", n), scene, |b, scene| {
            b.iter(|| stroke_layers(scene, &geometry))
        });
        for (name, mode) in [("flat", RenderMode::Flat), ("diffuse", RenderMode::Diffuse)] {
            group.bench_with_input(BenchmarkId::new(name, n), scene, |b, scene| {
                b.iter(|| render_rgba(scene, mode, &options).expect("renders"))
            });
        }
        group.bench_with_input(BenchmarkId::new("flat+png", n), scene, |b, scene| {
            b.iter(|| {
                render_rgba(scene, RenderMode::Flat, &options)
                    .and_then(|image| image.encode_png())
                    .expect("renders and encodes")
            })
        });
    }
    group.finish();

    // The per-stroke summary, from a best-of-five timing of each stage outside criterion.
    let best = best_of::best_of_five;
    let stages: [(&str, &Stage); 3] = [
        ("geometry", &|scene| drop(stroke_layers(scene, &geometry))),
        ("flat", &|scene| {
            drop(render_rgba(scene, RenderMode::Flat, &options).expect("renders"))
        }),
        ("diffuse", &|scene| {
            drop(render_rgba(scene, RenderMode::Diffuse, &options).expect("renders"))
        }),
    ];
    println!("\nper-stroke cost beyond N = 10 (best of 5):");
    for (name, stage) in stages {
        let times: Vec<Duration> = scenes.iter().map(|(_, s)| best(&|| stage(s))).collect();
        let line: Vec<String> = scenes
            .iter()
            .zip(&times)
            .skip(1)
            .map(|((n, _), t)| {
                let extra = t.saturating_sub(times[0]).as_secs_f64() * 1e3 / (*n - 10) as f64;
                format!(
                    "N={n}: {:.1} ms total, {extra:.4} ms/stroke",
                    t.as_secs_f64() * 1e3
                )
            })
            .collect();
        println!(
            "  {name:8} N=10: {:.1} ms; {}",
            times[0].as_secs_f64() * 1e3,
            line.join("; ")
        );
    }
}

criterion_group!(benches, scale);
criterion_main!(benches);
