//! Solve times: the ladybug diffusion-curve scene (its constraint image, made by the XML reader
//! in `xbsc-render` and checked there to be current) at 700 x 700 and 2048 x 2048, RGB, on one
//! thread, cold (also on every core), and after a small edit cold and warm-started; one-shot solves (a fresh solver,
//! as `xbsc diffuse` runs) of the ladybug and the zephyr scenes on one and on two threads; and,
//! once, BiCGSTAB, the XBSC paper's method, at the same tolerance, with the ratio of the two.
//!
//! `cargo bench -p xbsc-diffuse --bench solve -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, Criterion};
use std::hint::black_box;
use std::sync::OnceLock;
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
    let previous = one_thread(|| solver.solve(&constraints, &options, None)).unwrap();
    let edit = edited(&constraints);
    let edit_cold_stats = one_thread(|| solver.solve(&edit, &options, None))
        .unwrap()
        .stats;
    let warm_stats = one_thread(|| solver.solve(&edit, &options, Some(&previous.values)))
        .unwrap()
        .stats;
    eprintln!(
        "{label}: cold {} iterations; after the edit, cold {} and warm-started {}",
        previous.stats.iterations, edit_cold_stats.iterations, warm_stats.iterations
    );

    let mut group = c.benchmark_group(label);
    group.sample_size(10);
    group.bench_function("multigrid cold (reused solver)", |b| {
        b.iter(|| black_box(one_thread(|| solver.solve(&constraints, &options, None)).unwrap()))
    });
    // The same on every core (rayon's global pool: RAYON_NUM_THREADS, or one per core), as
    // the CLI and the renderer run.
    group.bench_function("multigrid cold (reused solver, every core)", |b| {
        b.iter(|| black_box(solver.solve(&constraints, &options, None).unwrap()))
    });
    group.bench_function("multigrid cold (fresh solver)", |b| {
        b.iter(|| {
            black_box(one_thread(|| xbsc_diffuse::solve(&constraints, &options, None)).unwrap())
        })
    });
    group.bench_function("multigrid cold, the edited scene", |b| {
        b.iter(|| black_box(one_thread(|| solver.solve(&edit, &options, None)).unwrap()))
    });
    // Resolver::resolve: only the regions the edit touches are solved again. Each sample is the
    // edit and its undo, two re-solves of the same regions.
    let mut resolver = Resolver::new(width, height, 3).unwrap();
    one_thread(|| resolver.resolve(&constraints, &options)).unwrap();
    let resolved = one_thread(|| resolver.resolve(&edit, &options))
        .unwrap()
        .stats;
    eprintln!(
        "{label}: resolve after the edit, {} iterations ({} free pixels in all)",
        resolved.iterations, resolved.free_pixels
    );
    one_thread(|| resolver.resolve(&constraints, &options)).unwrap();
    group.bench_function("multigrid resolve after a small edit, then its undo", |b| {
        b.iter(|| {
            black_box(one_thread(|| resolver.resolve(&edit, &options)).unwrap());
            black_box(one_thread(|| resolver.resolve(&constraints, &options)).unwrap())
        })
    });
    group.bench_function("multigrid warm after a small edit", |b| {
        b.iter(|| {
            black_box(one_thread(|| {
                solver.solve(&edit, &options, Some(&previous.values))
            }))
            .unwrap()
        })
    });
    group.finish();
}

/// One-shot solves, a fresh solver each time (what `xbsc diffuse` and `xbsc render` do), on
/// one thread and on two (the colour channels side by side).
fn one_shot(c: &mut Criterion) {
    for (file, label) in [
        ("lady_bug-700.png", "one-shot lady_bug 700x700 RGB"),
        ("zephyr-700.png", "one-shot zephyr 700x700 RGB"),
        ("lady_bug-2048.png", "one-shot lady_bug 2048x2048 RGB"),
    ] {
        let constraints = constraint_image(file);
        let options = SolveOptions::DEFAULT;
        let mut group = c.benchmark_group(label);
        group.sample_size(10);
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            group.bench_function(format!("{threads} thread(s)"), |b| {
                b.iter(|| {
                    pool.install(|| black_box(xbsc_diffuse::solve(&constraints, &options, None)))
                        .unwrap()
                })
            });
        }
        group.finish();
    }
}

fn solve_700(c: &mut Criterion) {
    bench_size(c, "lady_bug-700.png", "lady_bug 700x700 RGB");
}

fn solve_2048(c: &mut Criterion) {
    bench_size(c, "lady_bug-2048.png", "lady_bug 2048x2048 RGB");
}

/// `work` on one thread: the reused solver's figures are (the benchmark of the first wave).
fn one_thread<T: Send>(work: impl FnOnce() -> T + Send) -> T {
    static POOL: OnceLock<rayon::ThreadPool> = OnceLock::new();
    POOL.get_or_init(|| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
    })
    .install(work)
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
                let solution = one_thread(|| solver.solve(&constraints, options, None)).unwrap();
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

criterion_group!(benches, one_shot, solve_700, solve_2048);

fn main() {
    let filter_mentions_baseline = std::env::args().any(|a| a == "baseline");
    // `make bench` sets XBSC_BENCH_BASELINE so that the ratio to BiCGSTAB comes from the same
    // run as the criterion figures; the filter `baseline` runs the comparison alone.
    if filter_mentions_baseline || std::env::var_os("XBSC_BENCH_BASELINE").is_some() {
        one_thread(baseline);
        if filter_mentions_baseline {
            return;
        }
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
