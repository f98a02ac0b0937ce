//! The multigrid solver converges in a bounded number of iterations at every size and every
//! density of fixed pixels. On large grids with few fixed pixels the residual a tolerance
//! relative to `||b||` asks for lies below what storing the solution in `f32` allows; the
//! solver stops at that floor (see `SolveOptions::tolerance`) instead of iterating to its limit.

use xbsc_diffuse::{solve, Constraints, Solution, SolveOptions};

/// A short closed curve (a circle of radius 30 px drawn as 64 segments) with its inner colour
/// on the inside and nothing fixed outside: one small stroke on a large canvas.
fn one_short_curve(size: u32) -> Constraints {
    let mut constraints = Constraints::new(size, size, 3).unwrap();
    let (cx, cy) = (f64::from(size) * 0.3, f64::from(size) * 0.4);
    let n = 64;
    let points: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let angle = i as f64 / n as f64 * std::f64::consts::TAU;
            (cx + 30.0 * angle.cos(), cy + 30.0 * angle.sin())
        })
        .collect();
    let inner: Vec<Option<[f32; 4]>> = (0..n)
        .map(|i| Some([0.9, 0.2 + 0.5 * (i as f32 / n as f32), 0.1, 1.0]))
        .collect();
    constraints.draw_polyline(&points, &vec![None; n], &inner, true);
    constraints
}

/// 0.5/255: the required agreement with the exact discrete solution.
const HALF_LEVEL: f32 = 0.5 / 255.0;

/// Every free value lies between the smallest and largest fixed value (the maximum principle
/// of the discrete Laplacian, which the exact solution obeys), to within [`HALF_LEVEL`].
fn assert_within_fixed_range(constraints: &Constraints, solution: &Solution) {
    let channels = solution.channels;
    for k in 0..channels {
        let fixed = constraints
            .fixed_mask()
            .iter()
            .zip(constraints.values().chunks_exact(channels))
            .filter(|(&fixed, _)| fixed)
            .map(|(_, v)| v[k]);
        let (low, high) = fixed.fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        for value in solution.values.iter().skip(k).step_by(channels) {
            assert!(
                *value >= low - HALF_LEVEL && *value <= high + HALF_LEVEL,
                "channel {k}: {value} outside [{low}, {high}]"
            );
        }
    }
}

fn assert_converges_in_a_few_iterations(size: u32) {
    let constraints = one_short_curve(size);
    let solution = solve(&constraints, &SolveOptions::DEFAULT, None).unwrap();
    let stats = solution.stats;
    // 200 iterations (the limit) and not converged before the rounding floor.
    assert!(stats.converged, "{size}: {stats:?}");
    assert!(stats.iterations <= 3, "{size}: {stats:?}");
    assert_within_fixed_range(&constraints, &solution);
}

#[test]
fn one_short_curve_on_5000_by_5000_converges_in_a_few_iterations() {
    assert_converges_in_a_few_iterations(5000);
}

#[test]
#[ignore = "3 GB of memory (the 5000 x 5000 test takes 2.1 GB) and about 20 s at the test \
            profile's opt-level: run with `cargo test -p xbsc-diffuse --test convergence -- \
            --ignored`"]
fn one_short_curve_on_6000_by_6000_converges_in_a_few_iterations() {
    assert_converges_in_a_few_iterations(6000);
}

#[test]
fn one_fixed_pixel_on_a_large_grid_gives_its_value_everywhere() {
    // The exact solution is the constant: the solver comes within 0.5/255 of it in a few
    // iterations, though the right-hand side is four pixels' worth.
    let size = 3000;
    let mut constraints = Constraints::new(size, size, 3).unwrap();
    constraints.set_fixed(1234, 567, &[0.75, 0.3, 0.05]);
    let solution = solve(&constraints, &SolveOptions::DEFAULT, None).unwrap();
    assert!(solution.stats.converged, "{:?}", solution.stats);
    assert!(solution.stats.iterations <= 4, "{:?}", solution.stats);
    for pixel in solution.values.chunks_exact(3) {
        for (value, exact) in pixel.iter().zip([0.75f32, 0.3, 0.05]) {
            assert!(
                (value - exact).abs() < HALF_LEVEL,
                "{value} against {exact}"
            );
        }
    }
}

#[test]
fn every_density_of_fixed_pixels_converges_in_a_bounded_number_of_iterations() {
    let size = 700u32;
    let pixel_count = (size * size) as usize;
    // Deterministic "random" pixels: a multiplicative hash of the index.
    let hash = |i: usize| (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 40;
    for per_million in [0u64, 10, 1_000, 100_000, 500_000, 900_000, 999_999] {
        let mut constraints = one_short_curve(size);
        for index in 0..pixel_count {
            if hash(index) % 1_000_000 < per_million {
                let value = (hash(index + 7) % 1000) as f32 / 1000.0;
                let (x, y) = ((index as u32) % size, (index as u32) / size);
                constraints.set_fixed(x, y, &[value, 1.0 - value, 0.5]);
            }
        }
        let solution = solve(&constraints, &SolveOptions::DEFAULT, None).unwrap();
        let stats = solution.stats;
        assert!(stats.converged, "{per_million} per million: {stats:?}");
        assert!(
            stats.iterations <= 6,
            "{per_million} per million: {stats:?}"
        );
        assert_within_fixed_range(&constraints, &solution);
    }
    // Every pixel fixed but one, and every pixel fixed.
    let mut all = Constraints::new(64, 64, 3).unwrap();
    for y in 0..64 {
        for x in 0..64 {
            if (x, y) != (5, 9) {
                all.set_fixed(x, y, &[0.5, 0.25, 1.0]);
            }
        }
    }
    let solution = solve(&all, &SolveOptions::DEFAULT, None).unwrap();
    assert!(solution.stats.converged && solution.stats.iterations <= 1);
    assert!((solution.values[(9 * 64 + 5) * 3] - 0.5).abs() < 1e-6);
    all.set_fixed(5, 9, &[0.5, 0.25, 1.0]);
    let solution = solve(&all, &SolveOptions::DEFAULT, None).unwrap();
    assert_eq!(solution.stats.iterations, 0);
    assert_eq!(solution.stats.free_pixels, 0);
}
