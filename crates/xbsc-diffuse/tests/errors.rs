//! Bad inputs give errors that name what is wrong, never a panic.

use xbsc_diffuse::{solve, Constraints, DiffuseError, SolveOptions, Solver, MAX_PIXELS};

#[test]
fn zero_and_huge_sizes_are_refused_before_allocating() {
    assert_eq!(
        Constraints::new(0, 10, 3).unwrap_err(),
        DiffuseError::ZeroSize {
            width: 0,
            height: 10
        }
    );
    assert_eq!(
        Constraints::new(10, 0, 3).unwrap_err(),
        DiffuseError::ZeroSize {
            width: 10,
            height: 0
        }
    );
    // 4 billion pixels would need hundreds of GB: the check comes first.
    let error = Constraints::new(u32::MAX, u32::MAX, 3).unwrap_err();
    assert_eq!(
        error,
        DiffuseError::TooLarge {
            width: u32::MAX,
            height: u32::MAX,
            max_pixels: MAX_PIXELS
        }
    );
    assert!(error.to_string().contains("maximum"), "{error}");
    assert!(Solver::new(8193, 8192, 3).is_err());
    assert_eq!(
        Constraints::new(4, 4, 2).unwrap_err(),
        DiffuseError::Channels { channels: 2 }
    );
}

#[test]
fn no_fixed_pixel_is_an_error() {
    let constraints = Constraints::new(8, 8, 3).unwrap();
    let error = solve(&constraints, &SolveOptions::DEFAULT, None).unwrap_err();
    assert_eq!(error, DiffuseError::NoFixedPixels);
    assert!(error.to_string().contains("no fixed pixel"), "{error}");
}

#[test]
fn non_finite_values_name_the_pixel() {
    let mut constraints = Constraints::new(8, 8, 3).unwrap();
    constraints.set_fixed(3, 5, &[0.0, f32::NAN, 0.0]);
    let error = solve(&constraints, &SolveOptions::DEFAULT, None).unwrap_err();
    assert_eq!(
        error,
        DiffuseError::NonFiniteValue {
            x: 3,
            y: 5,
            channel: 1
        }
    );
    assert!(error.to_string().contains("(3, 5)"), "{error}");
}

#[test]
fn bad_warm_starts_options_and_grids_are_errors() {
    let mut constraints = Constraints::new(8, 8, 3).unwrap();
    constraints.set_fixed(0, 0, &[1.0, 1.0, 1.0]);
    let options = SolveOptions::DEFAULT;
    assert_eq!(
        solve(&constraints, &options, Some(&[0.0; 5])).unwrap_err(),
        DiffuseError::Length {
            what: "warm start",
            expected: 192,
            got: 5
        }
    );
    let mut warm = vec![0.0f32; 192];
    warm[3 * (8 * 2 + 1) + 2] = f32::INFINITY;
    assert_eq!(
        solve(&constraints, &options, Some(&warm)).unwrap_err(),
        DiffuseError::NonFiniteWarmStart {
            x: 1,
            y: 2,
            channel: 2
        }
    );
    for bad in [0.0, -1.0, 1.0, f32::NAN] {
        assert!(matches!(
            solve(&constraints, &options.with_tolerance(bad), None),
            Err(DiffuseError::Options(_))
        ));
    }
    assert!(matches!(
        solve(&constraints, &options.with_max_iterations(0), None),
        Err(DiffuseError::Options(_))
    ));
    let mut other = Solver::new(9, 8, 3).unwrap();
    assert!(matches!(
        other.solve(&constraints, &options, None),
        Err(DiffuseError::GridMismatch { .. })
    ));
    assert_eq!(
        Constraints::from_rgba8(2, 2, &[0; 15]).unwrap_err(),
        DiffuseError::ImageSize {
            width: 2,
            height: 2,
            bytes: 15
        }
    );
}

#[test]
fn a_grid_with_every_pixel_fixed_is_returned_as_is() {
    let mut constraints = Constraints::new(3, 2, 3).unwrap();
    for y in 0..2 {
        for x in 0..3 {
            constraints.set_fixed(x, y, &[x as f32 / 2.0, y as f32, 0.5]);
        }
    }
    let solution = solve(&constraints, &SolveOptions::DEFAULT, None).unwrap();
    assert_eq!(solution.values, constraints.values());
    assert_eq!(solution.stats.free_pixels, 0);
}
