//! Deformation benchmarks on the gallery's vase (paper Fig. 13/14) and apple (Fig. 11): the
//! paper's 100 annealing iterations (it reports about 1 s; the goal here is under 5 ms) and the
//! exact solver, each a full squash to 0.6 with markings following.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use xbsc::deform::{
    AnnealOptions, DeformOptions, DeformPlan, Method, SceneConstraints, Selection, Squash,
};
use xbsc::Scene;

fn example(name: &str) -> Scene {
    let path = format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    Scene::from_json_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn plan(scene: &Scene, selection: Selection) -> DeformPlan {
    DeformPlan::new(scene, &selection, &SceneConstraints::default()).unwrap()
}

fn bench_deform(c: &mut Criterion) {
    let vase = example("vase.json");
    let apple = example("apple.json");
    let vase_plan = plan(&vase, Selection::Strokes(vec!["vase".into()]));
    let apple_plan = plan(&apple, Selection::All);
    let squash = Squash::new(0.6);
    let anneal = DeformOptions {
        method: Method::Anneal(AnnealOptions::DEFAULT.with_iterations(100)),
        ..DeformOptions::default()
    };
    let exact = DeformOptions::default();

    c.bench_function("deform/anneal 100 iterations, vase", |b| {
        b.iter(|| black_box(vase_plan.apply(black_box(&squash), &anneal).unwrap()))
    });
    c.bench_function("deform/exact, vase", |b| {
        b.iter(|| black_box(vase_plan.apply(black_box(&squash), &exact).unwrap()))
    });
    c.bench_function("deform/exact, apple (all 5 strokes)", |b| {
        b.iter(|| black_box(apple_plan.apply(black_box(&squash), &exact).unwrap()))
    });
    c.bench_function("deform/bind markings, vase", |b| {
        b.iter(|| {
            black_box(plan(
                black_box(&vase),
                Selection::Strokes(vec!["vase".into()]),
            ))
        })
    });
}

criterion_group!(benches, bench_deform);
criterion_main!(benches);
