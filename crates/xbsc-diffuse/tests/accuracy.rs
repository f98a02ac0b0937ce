//! The iterative solver against exact answers: closed forms, a dense solve written here, and the
//! crate's direct (nested-dissection Cholesky) solve.

use xbsc_diffuse::{solve, solve_direct, Constraints, Method, Resolver, SolveOptions, Solver};

/// 0.5/255: the required agreement with the exact discrete solution.
const HALF_LEVEL: f32 = 0.5 / 255.0;

/// A small deterministic generator (xorshift64*), so the tests need no dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Random fixed pixels, curves and rings with random side colours on a `width` x `height` grid.
fn random_problem(width: u32, height: u32, channels: usize, seed: u64) -> Constraints {
    let mut rng = Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
    let mut constraints = Constraints::new(width, height, channels).unwrap();
    let (w, h) = (f64::from(width), f64::from(height));
    for _ in 0..3 {
        let closed = rng.unit() < 0.5;
        let centre = (rng.unit() * w, rng.unit() * h);
        let radius = (0.1 + 0.3 * rng.unit()) * w.min(h);
        let count = 3 + (rng.next() % 20) as usize;
        let points: Vec<(f64, f64)> = (0..count)
            .map(|k| {
                let angle = k as f64 / count as f64
                    * std::f64::consts::TAU
                    * if closed { 1.0 } else { 0.7 };
                let wobble = 0.7 + 0.6 * rng.unit();
                (
                    centre.0 + radius * wobble * angle.cos(),
                    centre.1 + radius * wobble * angle.sin(),
                )
            })
            .collect();
        let colour =
            |rng: &mut Rng| (rng.unit() < 0.85).then(|| std::array::from_fn(|_| rng.unit() as f32));
        let left: Vec<_> = (0..count).map(|_| colour(&mut rng)).collect();
        let right: Vec<_> = (0..count).map(|_| colour(&mut rng)).collect();
        constraints.draw_polyline(&points, &left, &right, closed);
    }
    for _ in 0..4 {
        let (x, y) = (
            (rng.next() % u64::from(width)) as u32,
            (rng.next() % u64::from(height)) as u32,
        );
        let value: Vec<f32> = (0..channels).map(|_| rng.unit() as f32).collect();
        constraints.set_fixed(x, y, &value);
    }
    constraints
}

/// The discrete system solved densely (Gaussian elimination with partial pivoting, `f64`):
/// `deg(p) u_p - sum_{free q ~ p} u_q = sum_{fixed q ~ p} g_q`.
fn dense_reference(constraints: &Constraints) -> Vec<f64> {
    let (w, h, channels) = (
        constraints.width() as usize,
        constraints.height() as usize,
        constraints.channels(),
    );
    let fixed = constraints.fixed_mask();
    let values = constraints.values();
    let free: Vec<usize> = (0..w * h).filter(|&i| !fixed[i]).collect();
    let mut index_of = vec![usize::MAX; w * h];
    for (k, &p) in free.iter().enumerate() {
        index_of[p] = k;
    }
    let n = free.len();
    let columns = n + channels;
    let mut m = vec![0.0f64; n * columns];
    for (row, &p) in free.iter().enumerate() {
        let (x, y) = (p % w, p / w);
        let neighbours = [
            (x > 0).then(|| p - 1),
            (x + 1 < w).then(|| p + 1),
            (y > 0).then(|| p - w),
            (y + 1 < h).then(|| p + w),
        ];
        for q in neighbours.into_iter().flatten() {
            m[row * columns + row] += 1.0;
            if fixed[q] {
                for c in 0..channels {
                    m[row * columns + n + c] += f64::from(values[q * channels + c]);
                }
            } else {
                m[row * columns + index_of[q]] -= 1.0;
            }
        }
    }
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&a, &b| {
                m[a * columns + col]
                    .abs()
                    .total_cmp(&m[b * columns + col].abs())
            })
            .unwrap();
        for k in 0..columns {
            m.swap(col * columns + k, pivot * columns + k);
        }
        for row in 0..n {
            if row != col {
                let factor = m[row * columns + col] / m[col * columns + col];
                if factor != 0.0 {
                    for k in col..columns {
                        m[row * columns + k] -= factor * m[col * columns + k];
                    }
                }
            }
        }
    }
    let mut solution = vec![0.0f64; w * h * channels];
    for p in 0..w * h {
        for c in 0..channels {
            solution[p * channels + c] = if fixed[p] {
                f64::from(values[p * channels + c])
            } else {
                let row = index_of[p];
                m[row * columns + n + c] / m[row * columns + row]
            };
        }
    }
    solution
}

fn max_difference(a: &[f32], b: impl IntoIterator<Item = f64>) -> f64 {
    a.iter()
        .zip(b)
        .map(|(&x, y)| (f64::from(x) - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn a_strip_between_two_fixed_ends_is_linear() {
    // u_i = i / (n - 1): the 1-D Laplace equation between 0 and 1.
    let n = 257u32;
    let mut constraints = Constraints::new(n, 1, 3).unwrap();
    constraints.set_fixed(0, 0, &[0.0, 1.0, 0.5]);
    constraints.set_fixed(n - 1, 0, &[1.0, 0.0, 0.5]);
    let solution = solve(
        &constraints,
        &SolveOptions::DEFAULT.with_tolerance(1e-6),
        None,
    )
    .unwrap();
    for i in 0..n as usize {
        let t = i as f32 / (n - 1) as f32;
        let pixel = &solution.values[i * 3..i * 3 + 3];
        assert!(
            (pixel[0] - t).abs() < 1e-4
                && (pixel[1] - (1.0 - t)).abs() < 1e-4
                && (pixel[2] - 0.5).abs() < 1e-4,
            "pixel {i}: {pixel:?}"
        );
    }
}

#[test]
fn two_fixed_columns_give_a_linear_ramp_and_the_border_has_zero_flux() {
    // Columns 0 and w-1 fixed at 0 and 1: u(x, y) = x / (w - 1) for every row, since the top and
    // bottom borders let no flux through.
    let (w, h) = (64u32, 37u32);
    let mut constraints = Constraints::new(w, h, 4).unwrap();
    for y in 0..h {
        constraints.set_fixed(0, y, &[0.0, 0.0, 0.0, 1.0]);
        constraints.set_fixed(w - 1, y, &[1.0, 1.0, 1.0, 1.0]);
    }
    let solution = solve(
        &constraints,
        &SolveOptions::DEFAULT.with_tolerance(1e-6),
        None,
    )
    .unwrap();
    for y in 0..h as usize {
        for x in 0..w as usize {
            let t = x as f32 / (w - 1) as f32;
            let pixel = &solution.values[(y * w as usize + x) * 4..][..4];
            assert!(
                (pixel[0] - t).abs() < 1e-4 && (pixel[3] - 1.0).abs() < 1e-4,
                "({x}, {y}): {pixel:?}"
            );
        }
    }
}

#[test]
fn one_fixed_pixel_floods_the_whole_grid() {
    let mut constraints = Constraints::new(50, 30, 3).unwrap();
    constraints.set_fixed(7, 11, &[0.2, 0.4, 0.8]);
    let solution = solve(&constraints, &SolveOptions::DEFAULT, None).unwrap();
    for pixel in solution.values.chunks(3) {
        assert!(
            (pixel[0] - 0.2).abs() < 1e-4
                && (pixel[1] - 0.4).abs() < 1e-4
                && (pixel[2] - 0.8).abs() < 1e-4,
            "{pixel:?}"
        );
    }
}

#[test]
fn the_direct_solve_matches_a_dense_solve() {
    for seed in 0..6 {
        let (w, h) = (7 + seed as u32 * 3, 5 + seed as u32 * 2);
        let constraints = random_problem(w, h, 3, seed);
        if constraints.fixed_count() == 0 {
            continue;
        }
        let direct = solve_direct(&constraints).unwrap();
        let dense = dense_reference(&constraints);
        let difference = max_difference(&direct.values, dense);
        assert!(
            difference < 1e-6,
            "seed {seed} ({w}x{h}): direct differs from dense by {difference}"
        );
    }
}

#[test]
fn multigrid_matches_the_dense_solve_on_small_grids() {
    for seed in 0..12 {
        let (w, h) = (5 + (seed as u32 * 7) % 23, 4 + (seed as u32 * 5) % 19);
        let constraints = random_problem(w, h, 3 + (seed % 2) as usize, seed + 100);
        if constraints.fixed_count() == 0 {
            continue;
        }
        let solution = solve(&constraints, &SolveOptions::DEFAULT, None).unwrap();
        let difference = max_difference(&solution.values, dense_reference(&constraints));
        assert!(
            difference < f64::from(HALF_LEVEL),
            "seed {seed} ({w}x{h}): {difference}"
        );
        assert!(solution.stats.converged);
    }
}

#[test]
fn one_pixel_wide_and_one_pixel_high_grids_solve() {
    // A strip with its two ends fixed: the solution is the linear ramp between them, on a
    // column as on a row, with 3 and with 4 channels (a single column has no cell of its
    // second colour in any row).
    for channels in [3, 4] {
        for (w, h) in [(1u32, 9u32), (9, 1), (1, 200), (130, 1)] {
            let mut constraints = Constraints::new(w, h, channels).unwrap();
            let last = (w - 1, h - 1);
            constraints.set_fixed(0, 0, &vec![0.0; channels]);
            constraints.set_fixed(last.0, last.1, &vec![1.0; channels]);
            let solution = solve(&constraints, &SolveOptions::DEFAULT, None).unwrap();
            let length = f64::from(w.max(h) - 1);
            let ramp = (0..w.max(h)).flat_map(|i| vec![f64::from(i) / length; channels]);
            let difference = max_difference(&solution.values, ramp);
            assert!(
                difference < f64::from(HALF_LEVEL),
                "{w}x{h}x{channels}: {difference}"
            );
        }
    }
}

#[test]
fn multigrid_matches_the_direct_solve_on_medium_grids() {
    for (seed, (w, h)) in [(200, 97), (128, 128), (61, 150), (300, 11)]
        .into_iter()
        .enumerate()
    {
        let constraints = random_problem(w, h, 3, seed as u64 + 7);
        let direct = solve_direct(&constraints).unwrap();
        let exact = || direct.values.iter().map(|&v| f64::from(v));
        let solution = solve(&constraints, &SolveOptions::DEFAULT, None).unwrap();
        let difference = max_difference(&solution.values, exact());
        assert!(
            difference < f64::from(HALF_LEVEL),
            "{w}x{h}: {difference} (stats {:?})",
            solution.stats
        );
        assert!(solution.stats.converged, "{w}x{h}: {:?}", solution.stats);
    }
}

#[test]
fn bicgstab_reaches_its_tolerance_and_a_tight_one_matches_the_direct_solve() {
    // At the same relative residual as multigrid BiCGSTAB leaves much more smooth error (about
    // 0.003 here at 1e-5), so the accuracy check uses a tolerance 10 times tighter.
    let constraints = random_problem(120, 90, 3, 8);
    let direct = solve_direct(&constraints).unwrap();
    let options = SolveOptions::DEFAULT
        .with_method(Method::BiCgStab)
        .with_tolerance(1e-6)
        .with_max_iterations(20_000);
    let solution = solve(&constraints, &options, None).unwrap();
    assert!(solution.stats.converged, "{:?}", solution.stats);
    let difference = max_difference(
        &solution.values,
        direct.values.iter().map(|&v| f64::from(v)),
    );
    assert!(
        difference < f64::from(HALF_LEVEL),
        "{difference} ({:?})",
        solution.stats
    );
}

#[test]
fn fixed_pixels_keep_their_exact_values() {
    let constraints = random_problem(90, 70, 4, 3);
    let solution = solve(&constraints, &SolveOptions::DEFAULT, None).unwrap();
    let fixed = constraints.fixed_mask();
    for (index, pixel) in solution.values.chunks(4).enumerate() {
        if fixed[index] {
            assert_eq!(
                pixel,
                &constraints.values()[index * 4..index * 4 + 4],
                "pixel {index}"
            );
        }
    }
}

#[test]
fn a_warm_start_from_the_solution_needs_no_more_work_and_one_after_an_edit_needs_less() {
    let mut constraints = random_problem(160, 120, 3, 11);
    let mut solver = Solver::new(160, 120, 3).unwrap();
    let options = SolveOptions::DEFAULT;
    let cold = solver.solve(&constraints, &options, None).unwrap();
    let again = solver
        .solve(&constraints, &options, Some(&cold.values))
        .unwrap();
    assert_eq!(again.stats.iterations, 0, "{:?}", again.stats);
    // A small edit: one short curve added.
    constraints.draw_polyline(
        &[(40.0, 40.0), (52.0, 47.0)],
        &[Some([1.0, 0.0, 0.0, 1.0]); 2],
        &[Some([0.0, 0.0, 1.0, 1.0]); 2],
        false,
    );
    let warm = solver
        .solve(&constraints, &options, Some(&cold.values))
        .unwrap();
    let fresh = solver.solve(&constraints, &options, None).unwrap();
    assert!(
        warm.stats.iterations <= fresh.stats.iterations,
        "warm {:?} cold {:?}",
        warm.stats,
        fresh.stats
    );
    let difference = max_difference(&warm.values, fresh.values.iter().map(|&v| f64::from(v)));
    assert!(difference < f64::from(HALF_LEVEL), "{difference}");
}

#[test]
fn a_solver_reused_across_problems_gives_the_same_answers_as_fresh_ones() {
    let mut solver = Solver::new(80, 60, 3).unwrap();
    for seed in 0..3 {
        let constraints = random_problem(80, 60, 3, seed + 40);
        let reused = solver
            .solve(&constraints, &SolveOptions::DEFAULT, None)
            .unwrap();
        let fresh = solve(&constraints, &SolveOptions::DEFAULT, None).unwrap();
        assert_eq!(reused.values, fresh.values);
    }
}

/// A closed ring of `count` points around `centre`, red inside and blue outside.
fn ring(constraints: &mut Constraints, centre: (f64, f64), radius: f64) {
    let count = 48;
    let points: Vec<(f64, f64)> = (0..count)
        .map(|k| {
            let angle = k as f64 / count as f64 * std::f64::consts::TAU;
            (
                centre.0 + radius * angle.cos(),
                centre.1 + radius * angle.sin(),
            )
        })
        .collect();
    constraints.draw_polyline(
        &points,
        &vec![Some([0.1, 0.2, 0.9, 1.0]); count],
        &vec![Some([0.9, 0.2, 0.1, 1.0]); count],
        true,
    );
}

#[test]
fn resolving_after_an_edit_matches_the_direct_solve_and_keeps_the_regions_it_does_not_touch() {
    let mut first = Constraints::new(160, 100, 3).unwrap();
    ring(&mut first, (45.0, 50.0), 30.0);
    ring(&mut first, (115.0, 50.0), 30.0);
    let mut solver = Resolver::new(160, 100, 3).unwrap();
    let before = solver.resolve(&first, &SolveOptions::DEFAULT).unwrap();
    assert!(before.stats.converged);

    // A short stroke inside the left ring.
    let mut edited = first.clone();
    edited.draw_polyline(
        &[(35.0, 45.0), (50.0, 52.0), (58.0, 48.0)],
        &[Some([1.0, 1.0, 0.0, 1.0]); 3],
        &[Some([0.0, 1.0, 0.0, 1.0]); 3],
        false,
    );
    let after = solver.resolve(&edited, &SolveOptions::DEFAULT).unwrap();
    assert!(after.stats.converged && after.stats.iterations > 0);
    let direct = solve_direct(&edited).unwrap();
    let difference = max_difference(&after.values, direct.values.iter().map(|&v| f64::from(v)));
    assert!(difference < f64::from(HALF_LEVEL), "{difference}");
    // The right ring's inside is a region the edit does not touch: unchanged to the bit.
    for y in 30..70 {
        for x in 100..130 {
            let i = (y * 160 + x) * 3;
            assert_eq!(
                after.values[i..i + 3],
                before.values[i..i + 3],
                "({x}, {y})"
            );
        }
    }
    // ... while the left ring's inside did change.
    let i = (50 * 160 + 45) * 3;
    assert_ne!(after.values[i..i + 3], before.values[i..i + 3]);

    // Undoing the stroke (its pixels freed) brings back the first solution.
    let undone = solver.resolve(&first, &SolveOptions::DEFAULT).unwrap();
    let difference = max_difference(&undone.values, before.values.iter().map(|&v| f64::from(v)));
    assert!(difference < f64::from(HALF_LEVEL), "{difference}");

    // Nothing changed: the same solution, no iteration.
    let again = solver.resolve(&first, &SolveOptions::DEFAULT).unwrap();
    assert_eq!(again.values, undone.values);
    assert_eq!(again.stats.iterations, 0);
}

#[test]
fn resolving_after_an_unconverged_solve_solves_the_whole_grid() {
    // An unconverged solution is no exact start for the untouched regions: the next resolve
    // must not keep them.
    let mut first = Constraints::new(160, 100, 3).unwrap();
    ring(&mut first, (45.0, 50.0), 30.0);
    ring(&mut first, (115.0, 50.0), 30.0);
    let mut solver = Resolver::new(160, 100, 3).unwrap();
    // One BiCGSTAB iteration from zero: far from the solution.
    let rough = SolveOptions::DEFAULT
        .with_method(Method::BiCgStab)
        .with_max_iterations(1);
    assert!(!solver.resolve(&first, &rough).unwrap().stats.converged);
    let mut edited = first.clone();
    edited.set_fixed(40, 50, &[1.0, 1.0, 1.0]);
    let after = solver.resolve(&edited, &SolveOptions::DEFAULT).unwrap();
    let direct = solve_direct(&edited).unwrap();
    let difference = max_difference(&after.values, direct.values.iter().map(|&v| f64::from(v)));
    assert!(difference < f64::from(HALF_LEVEL), "{difference}");
}

#[test]
fn resolving_after_a_small_edit_in_one_big_region_takes_fewer_iterations_than_a_cold_solve() {
    // Rings on a background that is one free region over most of the grid, as the editor's
    // eye: a short curve on it, given a slightly other colour, touches that region, so the
    // whole grid is solved again, from the previous solution. Its residual starts at about
    // 2% of ||b||, as the eye's after a drag.
    let (width, height) = (240, 160);
    let curve = |constraints: &mut Constraints, yellow: f32| {
        constraints.draw_polyline(
            &[(160.0, 20.0), (170.0, 24.0)],
            &[Some([1.0, yellow, 0.0, 1.0]); 2],
            &[Some([0.0, 0.6, 0.2, 1.0]); 2],
            false,
        );
    };
    let mut first = Constraints::new(width, height, 3).unwrap();
    for (x, y, radius) in [
        (45.0, 45.0, 30.0),
        (45.0, 120.0, 30.0),
        (120.0, 45.0, 30.0),
        (120.0, 120.0, 30.0),
        (195.0, 120.0, 30.0),
        (215.0, 40.0, 15.0),
    ] {
        ring(&mut first, (x, y), radius);
    }
    let mut edited = first.clone();
    curve(&mut first, 1.0);
    curve(&mut edited, 0.95);

    let options = SolveOptions::DEFAULT;
    let mut resolver = Resolver::new(width, height, 3).unwrap();
    assert!(resolver.resolve(&first, &options).unwrap().stats.converged);
    let warm = resolver.resolve(&edited, &options).unwrap();
    let cold = solve(&edited, &options, None).unwrap();
    assert!(warm.stats.converged, "{:?}", warm.stats);
    assert!(
        warm.stats.iterations < cold.stats.iterations,
        "warm {:?} cold {:?}",
        warm.stats,
        cold.stats
    );
    let direct = solve_direct(&edited).unwrap();
    let difference = max_difference(&warm.values, direct.values.iter().map(|&v| f64::from(v)));
    assert!(difference < f64::from(HALF_LEVEL), "{difference}");
}
