//! Solve times, one thread: the ladybug diffusion-curve scene (its constraint image, made by the
//! XML reader in `xbsc-render` and checked there to be current) at 700 x 700 and 2048 x 2048,
//! RGB, cold, and after a small edit cold and warm-started; and, once, BiCGSTAB, the XBSC
//! paper's method, at the same tolerance, with the ratio of the two.
//!
//! `cargo bench -p xbsc-diffuse --bench solve -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, Criterion};
use std::hint::black_box;
use std::time::{Duration, Instant};
use xbsc_diffuse::{Constraints, Method, Resolver, SolveOptions, Solver};

fn constraint_image(name: &str) -> Constraints {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("benches/data")
        .join(name);
    let file = std::fs::File::open(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let mut pixels = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut pixels).unwrap();
    assert_eq!(
        (info.color_type, info.bit_depth),
        (png::ColorType::Rgba, png::BitDepth::Eight)
    );
    Constraints::from_rgba8(info.width, info.height, &pixels[..info.buffer_size()]).unwrap()
}

/// A short red/blue stroke across the ladybug's shell: the "small edit" of a drag.
fn edited(constraints: &Constraints) -> Constraints {
    let mut edited = constraints.clone();
    let scale = f64::from(edited.width()) / 700.0;
    let stroke: Vec<(f64, f64)> = (0..20)
        .map(|k| {
            (
                (420.0 + 3.0 * k as f64) * scale,
                (300.0 + (k as f64 * 0.4).sin() * 12.0) * scale,
            )
        })
        .collect();
    edited.draw_polyline(
        &stroke,
        &[Some([0.9, 0.1, 0.1, 1.0]); 20],
        &[Some([0.1, 0.1, 0.9, 1.0]); 20],
        false,
    );
    edited
}

fn bench_size(c: &mut Criterion, file: &str, label: &str) {
    let constraints = constraint_image(file);
    let (width, height) = (constraints.width(), constraints.height());
    let options = SolveOptions::DEFAULT;
    let mut solver = Solver::new(width, height, 3).unwrap();
    let previous = solver.solve(&constraints, &options, None).unwrap();
    let edit = edited(&constraints);
    let edit_cold_stats = solver.solve(&edit, &options, None).unwrap().stats;
    let warm_stats = solver
        .solve(&edit, &options, Some(&previous.values))
        .unwrap()
        .stats;
    eprintln!(
        "{label}: cold {} iterations; after the edit, cold {} and warm-started {}",
        previous.stats.iterations, edit_cold_stats.iterations, warm_stats.iterations
    );

    let mut group = c.benchmark_group(label);
    group.sample_size(10);
    group.bench_function("multigrid cold (reused solver)", |b| {
        b.iter(|| black_box(solver.solve(&constraints, &options, None).unwrap()))
    });
    group.bench_function("multigrid cold (fresh solver)", |b| {
        b.iter(|| black_box(xbsc_diffuse::solve(&constraints, &options, None).unwrap()))
    });
    group.bench_function("multigrid cold, the edited scene", |b| {
        b.iter(|| black_box(solver.solve(&edit, &options, None).unwrap()))
    });
    // Resolver::resolve: only the regions the edit touches are solved again. Each sample is the
    // edit and its undo, two re-solves of the same regions.
    let mut resolver = Resolver::new(width, height, 3).unwrap();
    resolver.resolve(&constraints, &options).unwrap();
    let resolved = resolver.resolve(&edit, &options).unwrap().stats;
    eprintln!(
        "{label}: resolve after the edit, {} iterations ({} free pixels in all)",
        resolved.iterations, resolved.free_pixels
    );
    resolver.resolve(&constraints, &options).unwrap();
    group.bench_function("multigrid resolve after a small edit, then its undo", |b| {
        b.iter(|| {
            black_box(resolver.resolve(&edit, &options).unwrap());
            black_box(resolver.resolve(&constraints, &options).unwrap())
        })
    });
    group.bench_function("multigrid warm after a small edit", |b| {
        b.iter(|| {
            black_box(
                solver
                    .solve(&edit, &options, Some(&previous.values))
                    .unwrap(),
            )
        })
    });
    group.finish();
}

fn solve_700(c: &mut Criterion) {
    bench_size(c, "lady_bug-700.png", "lady_bug 700x700 RGB");
}

fn solve_2048(c: &mut Criterion) {
    bench_size(c, "lady_bug-2048.png", "lady_bug 2048x2048 RGB");
}

/// BiCGSTAB takes seconds per solve, too long for criterion's samples: timed a few times here,
/// against as many multigrid solves, and the ratio of the best times printed.
fn baseline() {
    let constraints = constraint_image("lady_bug-700.png");
    let options = SolveOptions::DEFAULT;
    let mut solver = Solver::new(700, 700, 3).unwrap();
    let best = |solver: &mut Solver, options: &SolveOptions, runs: usize| {
        (0..runs)
            .map(|_| {
                let start = Instant::now();
                let solution = solver.solve(&constraints, options, None).unwrap();
                (start.elapsed(), solution.stats)
            })
            .min_by_key(|(time, _)| *time)
            .unwrap()
    };
    let (multigrid, multigrid_stats) = best(&mut solver, &options, 5);
    let bicgstab_options = options
        .with_method(Method::BiCgStab)
        .with_max_iterations(100_000);
    let (bicgstab, bicgstab_stats) = best(&mut solver, &bicgstab_options, 2);
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    eprintln!(
        "lady_bug 700x700 RGB, tolerance {}: multigrid {:.1} ms ({} iterations), BiCGSTAB {:.0} ms ({} iterations, converged {}): {:.0} times faster",
        options.tolerance,
        ms(multigrid),
        multigrid_stats.iterations,
        ms(bicgstab),
        bicgstab_stats.iterations,
        bicgstab_stats.converged,
        bicgstab.as_secs_f64() / multigrid.as_secs_f64()
    );
}

criterion_group!(benches, solve_700, solve_2048);

fn main() {
    let filter_mentions_baseline = std::env::args().any(|a| a == "baseline");
    // `make bench` sets XBSC_BENCH_BASELINE so that the ratio to BiCGSTAB comes from the same
    // run as the criterion figures; the filter `baseline` runs the comparison alone.
    if filter_mentions_baseline || std::env::var_os("XBSC_BENCH_BASELINE").is_some() {
        baseline();
        if filter_mentions_baseline {
            return;
        }
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
