//! Flat and diffuse renders of the paper's eye (Fig. 10) and apple (Fig. 11) examples, 700
//! pixels wide (the paper's 700 × 700 timing). The paper reports about 2 s for the diffusion of a
//! 700 × 700 image with BiCGSTAB.
//!
//! `cargo bench -p xbsc-render --bench render -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;
use xbsc_render::{render_rgba, DiffusionSession, RenderMode, RenderOptions};

const EXAMPLES: [&str; 2] = ["eye", "apple"];

fn load(name: &str) -> Option<xbsc::Scene> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(format!("{name}.json"));
    let text = std::fs::read_to_string(&path).ok()?;
    match xbsc::Scene::from_json_str(&text) {
        Ok(scene) => Some(scene),
        Err(errors) => panic!("{}: {errors}", path.display()),
    }
}

fn renders(c: &mut Criterion) {
    let options = RenderOptions::DEFAULT.with_width(700);
    for name in EXAMPLES {
        let Some(scene) = load(name) else {
            eprintln!("examples/{name}.json not found; skipped");
            continue;
        };
        c.bench_function(&format!("flat/{name}"), |b| {
            b.iter(|| render_rgba(&scene, RenderMode::Flat, &options).unwrap())
        });
        c.bench_function(&format!("diffuse/{name}"), |b| {
            b.iter(|| render_rgba(&scene, RenderMode::Diffuse, &options).unwrap())
        });
        // The editor's case: the same scene again, warm-started from the last solution.
        let mut session = DiffusionSession::new();
        c.bench_function(&format!("diffuse-warm/{name}"), |b| {
            b.iter(|| session.render(&scene, &options).unwrap())
        });
    }
}

criterion_group!(benches, renders);
criterion_main!(benches);
