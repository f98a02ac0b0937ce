//! The solve on several threads gives the result of one thread to the bit: each channel is
//! solved by itself, whichever thread runs it. Native builds only (WebAssembly has one thread).
#![cfg(not(target_arch = "wasm32"))]

use xbsc_diffuse::{
    solve, solve_owned, solve_owned_to_rgba8, Constraints, DiffuseError, Resolver, Solution,
    SolveOptions, Solver,
};

/// The ladybug diffusion-curve scene's constraint image at 700 x 700 (the benchmark's).
fn lady_bug() -> Constraints {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/data/lady_bug-700.png");
    let file = std::fs::File::open(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let mut pixels = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut pixels).unwrap();
    Constraints::from_rgba8(info.width, info.height, &pixels[..info.buffer_size()]).unwrap()
}

/// `constraints` with a short red-and-blue stroke drawn over them (an edit, as a drag makes).
fn with_a_short_stroke(constraints: &Constraints) -> Constraints {
    let mut edited = constraints.clone();
    edited.draw_polyline(
        &[(420.0, 300.0), (450.0, 310.0), (480.0, 296.0)],
        &[Some([0.9, 0.1, 0.1, 1.0]); 3],
        &[Some([0.1, 0.1, 0.9, 1.0]); 3],
        false,
    );
    edited
}

/// Four channels: two rings of different colours and alphas, and a few fixed pixels.
fn rgba_rings() -> Constraints {
    let mut constraints = Constraints::new(301, 203, 4).unwrap();
    for (centre, colour) in [
        ((90.0, 100.0), [0.9, 0.2, 0.1, 0.5]),
        ((210.0, 90.0), [0.1, 0.4, 0.9, 1.0]),
    ] {
        let points: Vec<(f64, f64)> = (0..40)
            .map(|k| {
                let angle = f64::from(k) / 40.0 * std::f64::consts::TAU;
                (centre.0 + 60.0 * angle.cos(), centre.1 + 50.0 * angle.sin())
            })
            .collect();
        let inner = vec![Some(colour); 40];
        let outer = vec![Some([0.2, 0.8, 0.3, 0.25]); 40];
        constraints.draw_polyline(&points, &outer, &inner, true);
    }
    constraints.set_fixed(5, 7, &[1.0, 1.0, 0.0, 0.75]);
    constraints
}

fn on_threads<T: Send>(threads: usize, work: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(work)
}

fn assert_bit_identical(one: &Solution, many: &Solution, what: &str) {
    assert_eq!(one.stats, many.stats, "{what}: the stats differ");
    assert_eq!(one.values.len(), many.values.len());
    let differing = one
        .values
        .iter()
        .zip(&many.values)
        .filter(|(a, b)| a.to_bits() != b.to_bits())
        .count();
    assert_eq!(differing, 0, "{what}: {differing} values differ");
}

#[test]
fn the_one_shot_picture_is_the_solution_as_rgba8_on_any_thread_count() {
    let options = SolveOptions::DEFAULT;
    for (name, constraints) in [("lady_bug RGB", lady_bug()), ("rings RGBA", rgba_rings())] {
        let expected = on_threads(1, || solve(&constraints, &options, None).unwrap());
        let picture = expected.to_rgba8().unwrap();
        for threads in [1, 2, 3] {
            // Whatever the buffer held before: here bytes that are neither 0 nor 255.
            let mut rgba = vec![77u8; picture.len()];
            let stats = on_threads(threads, || {
                solve_owned_to_rgba8(constraints.clone(), &options, &mut rgba).unwrap()
            });
            assert_eq!(
                stats, expected.stats,
                "{name}, {threads} threads: the stats"
            );
            let differing = rgba.iter().zip(&picture).filter(|(a, b)| a != b).count();
            assert_eq!(
                differing, 0,
                "{name}, {threads} threads: {differing} bytes differ"
            );
        }
    }
    // A buffer of another size is refused, naming the sizes.
    let mut short = vec![0u8; 301 * 203 * 4 - 1];
    let error = solve_owned_to_rgba8(rgba_rings(), &options, &mut short).unwrap_err();
    assert!(
        matches!(error, DiffuseError::ImageSize { width: 301, height: 203, bytes } if bytes == 301 * 203 * 4 - 1),
        "{error:?}"
    );
}

#[test]
fn a_prepared_solver_gives_the_fresh_solvers_picture_solve_after_solve() {
    // Prepare, solve; prepare again over the buffers the solve left (their pages written to 0
    // once more), solve other constraints of the same grid; prepare stopped at once, solve:
    // each picture the one-shot picture of its constraints, on one thread and on two.
    let options = SolveOptions::DEFAULT;
    let lady_bug = lady_bug();
    let mut edited = lady_bug.clone();
    edited.set_fixed(350, 350, &[0.9, 0.1, 0.5]);
    let picture = |constraints: &Constraints| {
        let mut rgba = vec![0u8; constraints.grid().pixel_count() * 4];
        solve_owned_to_rgba8(constraints.clone(), &options, &mut rgba).unwrap();
        rgba
    };
    let (first, second) = (picture(&lady_bug), picture(&edited));
    let stop = std::sync::atomic::AtomicBool::new(true);
    for threads in [1, 2] {
        on_threads(threads, || {
            let mut solver = Solver::new(700, 700, 3).unwrap();
            for (step, constraints, expected, stop) in [
                ("first", &lady_bug, &first, None),
                ("second", &edited, &second, None),
                ("stopped", &lady_bug, &first, Some(&stop)),
            ] {
                solver.prepare(stop).unwrap();
                let mut rgba = vec![77u8; expected.len()];
                solver
                    .solve_owned_to_rgba8(constraints.clone(), &options, &mut rgba)
                    .unwrap();
                let differing = rgba.iter().zip(expected).filter(|(a, b)| a != b).count();
                assert_eq!(
                    differing, 0,
                    "{threads} threads, {step} solve: {differing} bytes differ"
                );
            }
        });
    }
    // The constraints of another grid are refused.
    let mut solver = Solver::new(699, 700, 3).unwrap();
    solver.prepare(None).unwrap();
    let mut rgba = vec![0u8; 700 * 700 * 4];
    assert!(solver
        .solve_owned_to_rgba8(lady_bug, &options, &mut rgba)
        .is_err());
}

#[test]
fn two_and_three_threads_give_the_one_thread_result_to_the_bit() {
    let options = SolveOptions::DEFAULT;
    for (name, constraints) in [("lady_bug RGB", lady_bug()), ("rings RGBA", rgba_rings())] {
        let one = on_threads(1, || solve(&constraints, &options, None).unwrap());
        assert!(one.stats.converged && one.stats.iterations > 0, "{name}");
        for threads in [2, 3] {
            let many = on_threads(threads, || solve(&constraints, &options, None).unwrap());
            assert_bit_identical(&one, &many, &format!("{name}, {threads} threads"));
        }
        // The one-shot solve over the constraints' own values.
        for threads in [1, 2] {
            let owned = on_threads(threads, || {
                solve_owned(constraints.clone(), &options, None).unwrap()
            });
            assert_bit_identical(&one, &owned, &format!("{name}, owned, {threads} threads"));
        }
        // Warm-started from a rough solution, too.
        let rough = options.with_max_iterations(1);
        let start = on_threads(1, || solve(&constraints, &rough, None).unwrap());
        let one = on_threads(1, || {
            solve(&constraints, &options, Some(&start.values)).unwrap()
        });
        let two = on_threads(2, || {
            solve(&constraints, &options, Some(&start.values)).unwrap()
        });
        assert_bit_identical(&one, &two, &format!("{name}, warm-started"));
    }
}

#[test]
fn a_resolve_on_two_threads_gives_the_one_thread_result() {
    let first = lady_bug();
    let edited = with_a_short_stroke(&first);
    let run = |threads| {
        on_threads(threads, || {
            let mut resolver = Resolver::new(700, 700, 3).unwrap();
            resolver.resolve(&first, &SolveOptions::DEFAULT).unwrap();
            resolver.resolve(&edited, &SolveOptions::DEFAULT).unwrap()
        })
    };
    assert_bit_identical(&run(1), &run(2), "resolve after an edit");
}

#[test]
fn the_fixed_pixels_keep_their_values_to_the_bit() {
    // -0.0 is the value that an addition of 0 would change (to +0.0).
    let mut constraints = rgba_rings();
    constraints.set_fixed(150, 190, &[-0.0, 0.3, -0.0, 1.0]);
    let index = (190 * 301 + 150) * 4;
    let expected: Vec<u32> = constraints.fixed_value(150, 190).unwrap()[..4]
        .iter()
        .map(|v| v.to_bits())
        .collect();
    let options = SolveOptions::DEFAULT;
    for (what, solution) in [
        ("solve", solve(&constraints, &options, None).unwrap()),
        (
            "solve_owned",
            solve_owned(constraints.clone(), &options, None).unwrap(),
        ),
    ] {
        let got: Vec<u32> = solution.values[index..index + 4]
            .iter()
            .map(|v| v.to_bits())
            .collect();
        assert_eq!(got, expected, "{what}");
    }
}

#[test]
fn the_passes_in_bands_give_the_one_thread_result_on_narrow_and_odd_grids() {
    // On two threads the third channel's passes run in bands of rows on levels of 128 rows
    // or more; on one thread none do. Grids one to a few pixels wide, heights odd and even
    // about the bands' threshold, fixed pixels scattered.
    let options = SolveOptions::DEFAULT;
    for (width, height) in [
        (1, 300),
        (2, 129),
        (7, 128),
        (33, 257),
        (130, 131),
        (5, 1000),
    ] {
        let mut constraints = Constraints::new(width, height, 3).unwrap();
        let mut state = 0x9e37_79b9_u32 ^ width ^ (height << 8);
        for y in 0..height {
            for x in 0..width {
                state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                if state >> 28 == 0 {
                    let value = (state >> 8) as f32 / (1u32 << 24) as f32;
                    constraints.set_fixed(x, y, &[value, 1.0 - value, 0.5 * value]);
                }
            }
        }
        constraints.set_fixed(0, 0, &[1.0, 0.0, 0.25]);
        let one = on_threads(1, || solve(&constraints, &options, None).unwrap());
        let two = on_threads(2, || solve(&constraints, &options, None).unwrap());
        assert!(one.stats.converged, "{width}x{height}: {:?}", one.stats);
        assert_bit_identical(&one, &two, &format!("{width}x{height}"));
    }
}

/// The solution with only `channels` (bits, [`SolveOptions::channels`]) taken from `part`:
/// `whole` elsewhere.
fn with_channels_of(whole: &Solution, part: &Solution, channels: u8) -> Vec<f32> {
    let n = whole.channels;
    let mut values = whole.values.clone();
    for (index, value) in values.iter_mut().enumerate() {
        if channels & (1 << (index % n)) != 0 {
            *value = part.values[index];
        }
    }
    values
}

#[test]
fn channels_solved_apart_are_those_of_a_solve_of_all_to_the_bit() {
    // What the editor's two workers do: one solves the first two channels, the other the rest.
    for (name, constraints) in [("lady_bug RGB", lady_bug()), ("rings RGBA", rgba_rings())] {
        let all = solve(&constraints, &SolveOptions::DEFAULT, None).unwrap();
        let low = solve(
            &constraints,
            &SolveOptions::DEFAULT.with_channels(0b0011),
            None,
        )
        .unwrap();
        let high = solve(
            &constraints,
            &SolveOptions::DEFAULT.with_channels(0b1100),
            None,
        )
        .unwrap();
        assert!(low.stats.converged && high.stats.converged, "{name}");
        let joined = with_channels_of(&low, &high, 0b1100);
        let differing = joined
            .iter()
            .zip(&all.values)
            .filter(|(a, b)| a.to_bits() != b.to_bits())
            .count();
        assert_eq!(differing, 0, "{name}: {differing} values differ");
        // The channels left out are 0 at the free pixels, their fixed values elsewhere.
        let n = constraints.channels();
        for (index, &value) in low.values.iter().enumerate() {
            let (pixel, channel) = (index / n, index % n);
            if channel >= 2 {
                let fixed = constraints.fixed_mask()[pixel];
                let expected = if fixed {
                    constraints.values()[index]
                } else {
                    0.0
                };
                assert_eq!(value.to_bits(), expected.to_bits(), "{name}: value {index}");
            }
        }
    }
}

#[test]
fn two_resolvers_sharing_the_channels_resolve_as_one_to_the_bit() {
    // A drag (an edit), a second edit from there, and back to the first problem (an undo):
    // each resolver solves its channels and adopts the other's after each solve.
    let first = lady_bug();
    let edited = with_a_short_stroke(&first);
    let mut again = edited.clone();
    again.draw_polyline(
        &[(40.0, 40.0), (660.0, 650.0)],
        &[Some([0.2, 0.9, 0.1, 1.0]); 2],
        &[Some([0.9, 0.9, 0.1, 1.0]); 2],
        false,
    );
    let options = SolveOptions::DEFAULT;
    let mut one = Resolver::new(700, 700, 3).unwrap();
    let mut low = Resolver::new(700, 700, 3).unwrap();
    let mut high = Resolver::new(700, 700, 3).unwrap();
    for (step, constraints) in [&first, &edited, &again, &first].into_iter().enumerate() {
        let expected = one.resolve(constraints, &options).unwrap();
        let a = low
            .resolve(constraints, &options.with_channels(0b0011))
            .unwrap();
        let b = high
            .resolve(constraints, &options.with_channels(0b1100))
            .unwrap();
        let plane = |s: &Solution, c: usize| -> Vec<f32> {
            s.values.iter().skip(c).step_by(3).copied().collect()
        };
        for c in 0..2 {
            high.adopt_channel(c, &plane(&a, c), a.stats.converged)
                .unwrap();
        }
        low.adopt_channel(2, &plane(&b, 2), b.stats.converged)
            .unwrap();
        let joined = Solution {
            values: with_channels_of(&a, &b, 0b1100),
            ..a.clone()
        };
        assert!(expected.stats.converged, "step {step}");
        assert_bit_identical(
            &Solution {
                stats: joined.stats,
                ..expected.clone()
            },
            &joined,
            &format!("step {step}"),
        );
    }
}

#[test]
fn a_channel_selection_or_adoption_that_does_not_fit_is_refused() {
    let constraints = lady_bug();
    // A fourth channel alone of an RGB grid: nothing to solve.
    let none = SolveOptions::DEFAULT.with_channels(0b1000);
    let error = solve(&constraints, &none, None).unwrap_err();
    assert!(
        error.to_string().contains("selects none of the 3 channels"),
        "{error}"
    );
    // The picture needs every colour channel.
    let mut rgba = vec![0u8; 700 * 700 * 4];
    let error = solve_owned_to_rgba8(
        constraints.clone(),
        &SolveOptions::DEFAULT.with_channels(0b0011),
        &mut rgba,
    )
    .unwrap_err();
    assert!(
        error.to_string().contains("leaves out a colour channel"),
        "{error}"
    );
    let mut resolver = Resolver::new(700, 700, 3).unwrap();
    let plane = vec![0.5f32; 700 * 700];
    let error = resolver.adopt_channel(2, &plane, true).unwrap_err();
    assert!(
        error.to_string().contains("resolve the problem first"),
        "{error}"
    );
    resolver
        .resolve(&constraints, &SolveOptions::DEFAULT.with_channels(0b0011))
        .unwrap();
    let error = resolver.adopt_channel(3, &plane, true).unwrap_err();
    assert!(error.to_string().contains("channel 3"), "{error}");
    let error = resolver.adopt_channel(2, &plane[1..], true).unwrap_err();
    assert!(
        matches!(
            error,
            DiffuseError::Length {
                expected: 490_000,
                got: 489_999,
                ..
            }
        ),
        "{error:?}"
    );
}
