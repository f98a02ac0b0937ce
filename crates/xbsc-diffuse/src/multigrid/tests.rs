use super::*;

/// A deterministic generator in `[0, 1)` (a 64-bit LCG), so the tests need no dependency.
struct Lcg(u64);

impl Lcg {
    fn unit(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// A hierarchy for a `width` x `height` grid of `N` channels with about a third of the
/// pixels fixed, the first always.
fn hierarchy<const N: usize>(width: usize, height: usize, seed: u64) -> Hierarchy {
    let mut rng = Lcg(seed);
    let mut fixed: Vec<bool> = (0..width * height).map(|_| rng.unit() < 0.3).collect();
    // At least one, so that the problem is nonsingular even on a tiny grid.
    fixed[0] = true;
    let mut hierarchy = Hierarchy::default();
    hierarchy.build(width, height, &fixed).unwrap();
    hierarchy
}

/// Random values at the unknowns of `op`, 0 elsewhere (the solver's invariant).
fn random_vector<const N: usize>(op: &Operator, rng: &mut Lcg) -> Vec<f32> {
    let layout = op.layout;
    let mut x = vec![0.0; layout.len(N)];
    for y in 0..layout.height {
        for column in 0..layout.width {
            if op.is_unknown(column, y) {
                for k in 0..N {
                    x[layout.index(N, column, y, k)] = rng.unit() - 0.5;
                }
            }
        }
    }
    x
}

fn assert_close(a: f32, b: f32, what: &str) {
    assert!((a - b).abs() < 1e-5, "{what}: {a} against {b}");
}

#[test]
fn the_row_kernels_apply_the_exact_stencils() {
    for (width, height) in [(13, 9), (12, 10), (1, 7), (6, 1)] {
        let hierarchy = hierarchy::<3>(width, height, 1);
        let mut rng = Lcg(2);
        let mut operators = vec![&hierarchy.fine];
        operators.extend(hierarchy.levels.iter());
        for op in operators {
            let layout = op.layout;
            let x = random_vector::<3>(op, &mut rng);
            let mut out = vec![0.0; layout.len(3)];
            op.apply::<3>(&x, &mut out);
            for y in 0..layout.height {
                for column in 0..layout.width {
                    for k in 0..3 {
                        assert_close(
                            out[layout.index(3, column, y, k)],
                            op.apply_at::<3>(&x, column, y, k),
                            &format!("{width}x{height}, cell ({column}, {y}) channel {k}"),
                        );
                    }
                }
            }
            // A x stays 0 off the cells (padding and unused slots).
            let mut on_cells = vec![false; out.len()];
            for y in 0..layout.height {
                for column in 0..layout.width {
                    for k in 0..3 {
                        on_cells[layout.index(3, column, y, k)] = true;
                    }
                }
            }
            for (slot, (&value, &cell)) in out.iter().zip(&on_cells).enumerate() {
                assert!(
                    cell || value == 0.0,
                    "slot {slot} off the cells holds {value}"
                );
            }
        }
    }
}

#[test]
fn the_coarse_operator_is_the_galerkin_product() {
    // A_c x_c = P^T A P x_c, P the piecewise-constant interpolation onto the unknowns.
    // 27 x 24 pixels coarsen once, to 14 x 12 cells.
    let hierarchy = hierarchy::<4>(27, 24, 3);
    assert_eq!(hierarchy.depth(), 2);
    let mut rng = Lcg(4);
    let (fine, coarse) = (&hierarchy.fine, &hierarchy.levels[0]);
    let (fl, cl) = (fine.layout, coarse.layout);
    let xc = random_vector::<4>(coarse, &mut rng);
    let mut x = vec![0.0; fl.len(4)];
    for y in 0..fl.height {
        for column in 0..fl.width {
            if fine.is_unknown(column, y) {
                for k in 0..4 {
                    x[fl.index(4, column, y, k)] = xc[cl.index(4, column / 2, y / 2, k)];
                }
            }
        }
    }
    let mut ax = vec![0.0; fl.len(4)];
    fine.apply::<4>(&x, &mut ax);
    let mut restricted = vec![0.0f32; cl.len(4)];
    for y in 0..fl.height {
        for column in 0..fl.width {
            for k in 0..4 {
                restricted[cl.index(4, column / 2, y / 2, k)] += ax[fl.index(4, column, y, k)];
            }
        }
    }
    let mut axc = vec![0.0; cl.len(4)];
    coarse.apply::<4>(&xc, &mut axc);
    for y in 0..cl.height {
        for column in 0..cl.width {
            for k in 0..4 {
                let q = cl.index(4, column, y, k);
                assert_close(axc[q], restricted[q], &format!("cell ({column}, {y})"));
            }
        }
    }
}

#[test]
fn the_nested_iteration_leaves_a_residual_orthogonal_to_the_coarse_space() {
    // 30 x 20 pixels coarsen once, to 15 x 10 cells, solved exactly: then P^T (b - A u) = 0
    // after u = P A_1^-1 P^T b (Galerkin orthogonality).
    let hierarchy = hierarchy::<3>(30, 20, 7);
    assert_eq!(hierarchy.depth(), 2);
    let mut rng = Lcg(8);
    let b = random_vector::<3>(&hierarchy.fine, &mut rng);
    let mut u = vec![0.0; hierarchy.fine.layout.len(3)];
    let mut workspace = Workspace::default();
    workspace.fit(&hierarchy, 3, false).unwrap();
    hierarchy.add_coarse_solution::<3>(&mut workspace, &b, &mut u);
    let (fine, coarse) = (&hierarchy.fine, &hierarchy.levels[0]);
    let (fl, cl) = (fine.layout, coarse.layout);
    let mut r = vec![0.0; fl.len(3)];
    fine.residual::<3>(&u, &b, &mut r);
    let mut restricted = vec![0.0f32; cl.len(3)];
    let mut restricted_b = vec![0.0f32; cl.len(3)];
    for y in 0..fl.height {
        for column in 0..fl.width {
            for k in 0..3 {
                let (p, q) = (fl.index(3, column, y, k), cl.index(3, column / 2, y / 2, k));
                restricted[q] += r[p];
                restricted_b[q] += b[p];
            }
        }
    }
    let size = |v: &[f32]| v.iter().fold(0.0f32, |m, &x| m.max(x.abs()));
    assert!(size(&restricted_b) > 0.1);
    assert!(size(&restricted) < 1e-5, "{}", size(&restricted));
    assert!(u.iter().any(|&v| v != 0.0));
    // The correction leaves the fixed pixels at 0.
    for y in 0..fl.height {
        for column in 0..fl.width {
            if !fine.is_unknown(column, y) {
                assert_eq!(u[fl.index(3, column, y, 0)], 0.0);
            }
        }
    }
}

#[test]
fn a_red_black_sweep_leaves_no_residual_at_the_black_cells() {
    // What lets the restriction compute the residual at the red cells only.
    let hierarchy = hierarchy::<3>(12, 10, 5);
    let mut rng = Lcg(6);
    let fine = &hierarchy.fine;
    let layout = fine.layout;
    let b = random_vector::<3>(fine, &mut rng);
    let mut x = vec![0.0; layout.len(3)];
    for yp in 1..=layout.height {
        fine.relax_row_from_zero::<3>(&mut x, &b, 0, yp);
    }
    for yp in 1..=layout.height {
        fine.relax_row::<3>(&mut x, &b, 0, yp, 1);
    }
    let mut r = vec![0.0; layout.len(3)];
    fine.residual::<3>(&x, &b, &mut r);
    let mut red_residual = 0.0f32;
    for y in 0..layout.height {
        for column in 0..layout.width {
            let value = r[layout.index(3, column, y, 0)].abs();
            if (column + y) & 1 == 1 {
                assert!(value < 1e-5, "black ({column}, {y}): {value}");
            } else {
                red_residual = red_residual.max(value);
            }
        }
    }
    assert!(red_residual > 1e-3, "the red residual is {red_residual}");
}

#[test]
fn a_preconditioner_cycle_is_symmetric() {
    // (B b1) . b2 == b1 . (B b2): what the conjugate gradients need of it.
    // 61 x 53 pixels, then 31 x 27 and 16 x 14 cells.
    let hierarchy = hierarchy::<3>(61, 53, 9);
    assert!(hierarchy.depth() >= 3);
    let mut rng = Lcg(10);
    let mut b1 = random_vector::<3>(&hierarchy.fine, &mut rng);
    let mut b2 = random_vector::<3>(&hierarchy.fine, &mut rng);
    let len = hierarchy.fine.layout.len(3);
    let (mut z1, mut z2) = (vec![0.0; len], vec![0.0; len]);
    let mut workspace = Workspace::default();
    workspace.fit(&hierarchy, 3, false).unwrap();
    hierarchy.precondition::<3>(&mut workspace, &mut b1, &mut z1);
    hierarchy.precondition::<3>(&mut workspace, &mut b2, &mut z2);
    let span = hierarchy.fine.layout.span;
    let (a, b) = (
        channel_dots::<3>(span, &z1, &b2),
        channel_dots::<3>(span, &b1, &z2),
    );
    for k in 0..3 {
        assert!(
            (a[k] - b[k]).abs() < 1e-4 * a[k].abs().max(1.0),
            "channel {k}: {} against {}",
            a[k],
            b[k]
        );
    }
}

#[test]
fn the_pixels_inverse_diagonal_is_exactly_one_over_d() {
    use super::kernels::Inverse;
    for (width, height) in [(1, 1), (1, 7), (6, 1), (2, 5), (3, 3), (13, 9), (12, 10)] {
        let hierarchy = hierarchy::<1>(width, height, 3);
        let fine = &hierarchy.fine;
        for y in 0..height {
            for x in 0..width {
                let (yp, colour) = (y + 1, (x + y) & 1);
                let j = x / 2;
                let Inverse::Pixels { diagonal, inner } = fine.inverse_row(yp, colour) else {
                    panic!("the pixels store no inverse");
                };
                let (_, end) = fine.pixel_inverses(yp);
                let at_end = fine.row_ends(yp, colour).contains(&Some(j));
                let d = diagonal[1 + j];
                let got = if d > 0.0 {
                    if at_end {
                        end
                    } else {
                        inner
                    }
                } else {
                    0.0
                };
                let expected = if d > 0.0 { 1.0 / d } else { 0.0 };
                assert_eq!(
                    got.to_bits(),
                    expected.to_bits(),
                    "{width}x{height} ({x}, {y})"
                );
            }
        }
    }
}

thread_local! {
    /// The rows from which this thread's passes run in bands (see `passes::band_min_rows`).
    pub(super) static BAND_MIN_ROWS: std::cell::Cell<usize> =
        const { std::cell::Cell::new(super::passes::BAND_MIN_ROWS) };
}

/// The bits of every vector and sum the fused passes give on a level of `height` rows, from
/// the same random inputs, with the passes in bands from `band_rows` rows on.
fn pass_outputs<const N: usize>(height: usize, band_rows: usize) -> Vec<Vec<u32>> {
    use super::passes::{Restriction, Sweeps, Update};
    use super::transfer::Interpolation;
    BAND_MIN_ROWS.with(|rows| rows.set(band_rows));
    let hierarchy = hierarchy::<N>(61, height, 12);
    let (fine, next) = (&hierarchy.fine, &hierarchy.levels[0]);
    let mut rng = Lcg(13);
    let mut vector = |op: &Operator| random_vector::<N>(op, &mut rng);
    let (mut b, mut x, mut u, p) = (vector(fine), vector(fine), vector(fine), vector(fine));
    let (z, coarse_x) = (vector(fine), vector(next));
    let mut coarse_b = vec![0.0; next.layout.len(N)];
    let mut scratch = Scratch::default();
    scratch.fit(&fine.layout, N, true).unwrap();
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let sum_bits = |sums: &[f64]| {
        sums.iter()
            .map(|s| s.to_bits() as u32 ^ (s.to_bits() >> 32) as u32)
            .collect::<Vec<_>>()
    };
    let mut outputs = Vec::new();
    for (count, zero_start, update) in [(2, true, true), (1, false, false), (2, false, true)] {
        let sweeps = Sweeps { count, zero_start };
        let coarse = Restriction {
            layout: &next.layout,
            b: &mut coarse_b,
        };
        let alpha = std::array::from_fn(|k| 0.3 + 0.1 * k as f32);
        let update = update.then_some(Update {
            alpha,
            p: &p,
            u: &mut u,
        });
        let squares =
            fine.smooth_and_restrict::<N>(&mut b, &mut x, sweeps, &mut scratch, coarse, update);
        outputs.extend([
            bits(&b),
            bits(&x),
            bits(&u),
            bits(&coarse_b),
            sum_bits(&squares),
        ]);
    }
    for sweeps in [1, 2] {
        let coarse = Interpolation {
            layout: &next.layout,
            x: &coarse_x,
        };
        let dots = fine.correct_and_smooth::<N>(&b, &mut x, sweeps, &mut scratch, coarse, true);
        outputs.extend([bits(&x), sum_bits(&dots)]);
    }
    let mut direction = vec![0.0; fine.layout.len(N)];
    for beta in [None, Some(std::array::from_fn(|k| 0.7 - 0.2 * k as f32))] {
        let dots = fine.update_direction::<N>(&z, beta, &mut direction, &b, &mut scratch);
        outputs.extend([
            bits(&direction),
            sum_bits(&dots.p_ap),
            sum_bits(&dots.r_ap),
            sum_bits(&dots.ap_ap),
        ]);
    }
    let (norms, x_norms) = fine.negated_product::<N>(&x, &mut b, &mut scratch);
    outputs.extend([bits(&b), sum_bits(&norms), sum_bits(&x_norms)]);
    let coarse = Restriction {
        layout: &next.layout,
        b: &mut coarse_b,
    };
    fine.restrict::<N>(&b, coarse, &mut scratch);
    let coarse = Interpolation {
        layout: &next.layout,
        x: &coarse_x,
    };
    fine.interpolate::<N>(&mut x, 1.6, coarse, &mut scratch);
    outputs.extend([bits(&coarse_b), bits(&x)]);
    BAND_MIN_ROWS.with(|rows| rows.set(super::passes::BAND_MIN_ROWS));
    outputs
}

#[test]
fn a_pass_in_two_bands_gives_the_bits_of_one_in_a_single_part() {
    // Heights odd and even, the seam at either parity of the blocks' rows; one channel and
    // three. The bands run side by side where the pool has threads.
    for height in [40, 41, 57, 70] {
        let single = pass_outputs::<1>(height, usize::MAX);
        let banded = pass_outputs::<1>(height, 0);
        for (i, (a, b)) in single.iter().zip(&banded).enumerate() {
            assert!(a == b, "height {height}, output {i} differs in bands");
        }
        assert!(single.iter().flatten().any(|&bits| bits != 0));
        let single = pass_outputs::<3>(height, usize::MAX);
        let banded = pass_outputs::<3>(height, 0);
        for (i, (a, b)) in single.iter().zip(&banded).enumerate() {
            assert!(
                a == b,
                "height {height}, three channels, output {i} differs in bands"
            );
        }
    }
}

#[test]
fn the_foreseen_residual_is_the_one_the_update_leaves() {
    // `r . r - 2 alpha r . A p + alpha^2 A p . A p` from the direction's dots against
    // `||r - alpha A p||^2` from the update itself, for steps of several lengths.
    for (width, height) in [(61, 47), (200, 130)] {
        let hierarchy = hierarchy::<2>(width, height, 21);
        let fine = &hierarchy.fine;
        let mut rng = Lcg(22);
        let r = random_vector::<2>(fine, &mut rng);
        let z = random_vector::<2>(fine, &mut rng);
        let mut scratch = Scratch::default();
        scratch.fit(&fine.layout, 2, false).unwrap();
        let mut p = vec![0.0; fine.layout.len(2)];
        let dots = fine.update_direction::<2>(&z, None, &mut p, &r, &mut scratch);
        let rr = crate::layout::channel_dots::<2>(fine.layout.span, &r, &r);
        for alpha in [[0.1, 0.7], [0.5, 0.05], [1.3, 0.9]] {
            let (mut r_after, mut u) = (r.clone(), vec![0.0; r.len()]);
            let update = passes::Update {
                alpha,
                p: &p,
                u: &mut u,
            };
            let squares = fine.update::<2>(&mut r_after, update, &mut scratch);
            for k in 0..2 {
                let a = f64::from(alpha[k]);
                let foreseen = rr[k] - 2.0 * a * dots.r_ap[k] + a * a * dots.ap_ap[k];
                let relative = (foreseen - squares[k]).abs() / squares[k];
                assert!(
                    relative < 1e-4,
                    "{width}x{height}, channel {k}, alpha {a}: foreseen {foreseen}, update {}",
                    squares[k]
                );
            }
            // The last step's update of `u` alone is the update's.
            let mut u_alone = vec![0.0; r.len()];
            fine.add_scaled::<2>(&mut u_alone, alpha, &p);
            assert_eq!(u_alone, u);
        }
    }
}
