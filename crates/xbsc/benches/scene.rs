//! Reading and writing (pretty and compact) scene files of many small strokes (the scale benchmarks' random scenes,
//! `xbsc-render/benches/support/random_scene.rs`), at N = 10, 100, 1,000 and 10,000 strokes:
//! all three should be linear in N. The summary printed at the end gives the cost per stroke of each
//! stage (best of five).
//!
//! `cargo bench -p xbsc --bench scene -- --warm-up-time 1 --measurement-time 3`

#[path = "../../xbsc-render/benches/support/best_of.rs"]
mod best_of;
#[path = "../../xbsc-render/benches/support/random_scene.rs"]
mod random_scene;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;
use std::time::Duration;
use xbsc::Scene;

const COUNTS: [usize; 4] = [10, 100, 1_000, 10_000];
const SEED: u64 = 1;

fn scene_io(c: &mut Criterion) {
    let texts: Vec<(usize, String)> = COUNTS
        .iter()
        .map(|&n| (n, random_scene::random_scene(n, SEED).to_json_string()))
        .collect();
    let mut group = c.benchmark_group("scene");
    group.sample_size(10);
    for (n, text) in &texts {
        let scene = Scene::from_json_str(text).expect("a generated scene reads");
        group.bench_with_input(BenchmarkId::new("read", n), text, |b, text| {
            b.iter(|| Scene::from_json_str(black_box(text)).expect("reads"))
        });
        group.bench_with_input(BenchmarkId::new("write", n), &scene, |b, scene| {
            b.iter(|| black_box(scene).to_json_string())
        });
        group.bench_with_input(BenchmarkId::new("write compact", n), &scene, |b, scene| {
            b.iter(|| black_box(scene).to_json_compact())
        });
    }
    group.finish();

    let best = best_of::best_of_five;
    println!("\nper stroke (best of 5):");
    for (n, text) in &texts {
        let scene = Scene::from_json_str(text).expect("reads");
        let read = best(&|| drop(Scene::from_json_str(text)));
        let write = best(&|| drop(scene.to_json_string()));
        let compact = best(&|| drop(scene.to_json_compact()));
        let ms = |t: Duration| t.as_secs_f64() * 1e3;
        let per = |t: Duration| ms(t) / *n as f64;
        println!(
            "  N={n:6} ({:.2} MB): read {:.2} ms ({:.4} ms/stroke), write {:.2} ms ({:.4} ms/stroke), \
             compact {:.2} ms ({:.4} ms/stroke)",
            text.len() as f64 / 1e6,
            ms(read),
            per(read),
            ms(write),
            per(write),
            ms(compact),
            per(compact),
        );
    }
}

criterion_group!(benches, scene_io);
criterion_main!(benches);
