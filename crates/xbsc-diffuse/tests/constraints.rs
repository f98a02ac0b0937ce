//! The constraint rasteriser: sides, interpolation, leak blocking, nearest curve, image format.

use xbsc_diffuse::{solve, Constraints, SolveOptions};

const RED: [f32; 4] = [1.0, 0.0, 0.0, 1.0];
const BLUE: [f32; 4] = [0.0, 0.0, 1.0, 1.0];
const GREEN: [f32; 4] = [0.0, 1.0, 0.0, 1.0];

fn value(constraints: &Constraints, x: u32, y: u32) -> Option<[f32; 3]> {
    constraints.fixed_value(x, y).map(|v| [v[0], v[1], v[2]])
}

#[test]
fn walking_east_the_left_side_is_above_on_screen() {
    // y points down: walking east along y = 10, "left" is the row above (smaller y).
    let mut constraints = Constraints::new(20, 20, 3).unwrap();
    constraints.draw_polyline(
        &[(2.0, 10.0), (18.0, 10.0)],
        &[Some(RED); 2],
        &[Some(BLUE); 2],
        false,
    );
    assert_eq!(value(&constraints, 10, 9), Some([1.0, 0.0, 0.0]));
    assert_eq!(value(&constraints, 10, 10), Some([0.0, 0.0, 1.0]));
    // Centres 1.5 px away are beyond the band.
    assert!(!constraints.is_fixed(10, 8) && !constraints.is_fixed(10, 11));
    // Walking west swaps the sides.
    let mut reversed = Constraints::new(20, 20, 3).unwrap();
    reversed.draw_polyline(
        &[(18.0, 10.0), (2.0, 10.0)],
        &[Some(RED); 2],
        &[Some(BLUE); 2],
        false,
    );
    assert_eq!(value(&reversed, 10, 9), Some([0.0, 0.0, 1.0]));
    assert_eq!(value(&reversed, 10, 10), Some([1.0, 0.0, 0.0]));
}

#[test]
fn colours_are_interpolated_along_segments_and_none_leaves_a_side_free() {
    let mut constraints = Constraints::new(40, 10, 3).unwrap();
    constraints.draw_polyline(
        &[(0.0, 5.0), (40.0, 5.0)],
        &[Some([0.0; 4]), Some([1.0; 4])],
        &[None, None],
        false,
    );
    for x in 0..40 {
        // Pixel x has its centre at x + 0.5, so the parameter is (x + 0.5) / 40.
        let expected = (x as f32 + 0.5) / 40.0;
        let got = value(&constraints, x, 4).unwrap()[0];
        assert!((got - expected).abs() < 1e-6, "x {x}: {got} vs {expected}");
        assert!(!constraints.is_fixed(x, 5), "the right side is free");
    }
}

#[test]
fn a_centre_on_the_curve_gets_the_mean_of_both_sides() {
    let mut constraints = Constraints::new(10, 10, 3).unwrap();
    constraints.draw_polyline(
        &[(0.0, 4.5), (10.0, 4.5)],
        &[Some(RED); 2],
        &[Some(BLUE); 2],
        false,
    );
    assert_eq!(value(&constraints, 3, 4), Some([0.5, 0.0, 0.5]));
    assert_eq!(value(&constraints, 3, 3), Some([1.0, 0.0, 0.0]));
    assert_eq!(value(&constraints, 3, 5), Some([0.0, 0.0, 1.0]));
}

/// The pixels reachable from `(x, y)` through 4-neighbour steps over free pixels.
fn flood(constraints: &Constraints, x: u32, y: u32) -> Vec<bool> {
    let (w, h) = (constraints.width() as usize, constraints.height() as usize);
    let mut seen = vec![false; w * h];
    let mut stack = vec![(x as usize, y as usize)];
    while let Some((x, y)) = stack.pop() {
        let index = y * w + x;
        if seen[index] || constraints.fixed_mask()[index] {
            continue;
        }
        seen[index] = true;
        if x > 0 {
            stack.push((x - 1, y));
        }
        if x + 1 < w {
            stack.push((x + 1, y));
        }
        if y > 0 {
            stack.push((x, y - 1));
        }
        if y + 1 < h {
            stack.push((x, y + 1));
        }
    }
    seen
}

#[test]
fn closed_curves_do_not_leak() {
    // Circles and thin diamonds of many sizes and sub-pixel offsets, coarsely sampled: the inside
    // never connects to the outside through 4-neighbour steps.
    for step in 0..40 {
        let radius = 1.6 + step as f64 * 0.37;
        let centre = (
            25.0 + (step as f64 * 0.137).fract(),
            25.0 + (step as f64 * 0.291).fract(),
        );
        for (count, squash) in [(5usize, 1.0), (9, 1.0), (64, 1.0), (4, 0.3)] {
            let points: Vec<(f64, f64)> = (0..count)
                .map(|k| {
                    let angle = k as f64 / count as f64 * std::f64::consts::TAU + 0.3;
                    (
                        centre.0 + radius * angle.cos(),
                        centre.1 + squash * radius * angle.sin(),
                    )
                })
                .collect();
            let mut constraints = Constraints::new(50, 50, 3).unwrap();
            constraints.draw_polyline(
                &points,
                &vec![Some(RED); count],
                &vec![Some(BLUE); count],
                true,
            );
            let outside = flood(&constraints, 0, 0);
            let (cx, cy) = (centre.0.floor() as usize, centre.1.floor() as usize);
            assert!(
                !outside[cy * 50 + cx],
                "radius {radius} with {count} points leaks"
            );
        }
    }
}

#[test]
fn the_nearest_curve_wins_and_set_fixed_is_never_overwritten() {
    let mut constraints = Constraints::new(20, 20, 3).unwrap();
    constraints.set_fixed(5, 10, &[0.25, 0.25, 0.25]);
    // A curve at y = 10.9: pixel row 10 (centre 10.5) is 0.4 away.
    constraints.draw_polyline(
        &[(0.0, 10.9), (20.0, 10.9)],
        &[Some(RED); 2],
        &[Some(BLUE); 2],
        false,
    );
    // A second curve at y = 10.2 is nearer to row 10 (0.3 away) and takes it ...
    constraints.draw_polyline(
        &[(0.0, 10.2), (20.0, 10.2)],
        &[Some(GREEN); 2],
        &[Some(GREEN); 2],
        false,
    );
    assert_eq!(value(&constraints, 12, 10), Some([0.0, 1.0, 0.0]));
    // ... but row 11 (centre 11.5) is nearer to the first curve (0.6 against 1.3).
    assert_eq!(value(&constraints, 12, 11), Some([0.0, 0.0, 1.0]));
    assert_eq!(value(&constraints, 5, 10), Some([0.25, 0.25, 0.25]));
}

#[test]
fn bad_polylines_draw_nothing_and_do_not_panic() {
    let mut constraints = Constraints::new(16, 16, 4).unwrap();
    constraints.draw_polyline(&[], &[], &[], true);
    constraints.draw_polyline(&[(3.0, 3.0)], &[Some(RED)], &[Some(RED)], false);
    constraints.draw_polyline(
        &[(3.0, 3.0), (3.0, 3.0)],
        &[Some(RED); 2],
        &[Some(RED); 2],
        true,
    );
    constraints.draw_polyline(
        &[(f64::NAN, 1.0), (f64::INFINITY, 2.0)],
        &[Some(RED); 2],
        &[Some(RED); 2],
        false,
    );
    constraints.draw_polyline(
        &[(-1e300, -1e300), (-1e299, -1e300)],
        &[Some(RED); 2],
        &[Some(RED); 2],
        false,
    );
    assert_eq!(constraints.fixed_count(), 0);
    // Shorter colour lists: the missing vertices have no colour, so only the first segment's
    // left side (one coloured end) is drawn.
    constraints.draw_polyline(
        &[(0.0, 8.0), (8.0, 8.0), (16.0, 8.0)],
        &[Some(RED)],
        &[],
        false,
    );
    assert!(
        constraints.is_fixed(4, 7) && !constraints.is_fixed(12, 7) && !constraints.is_fixed(4, 8)
    );
    // Far outside the canvas: clipped, nothing drawn.
    let before = constraints.fixed_count();
    constraints.draw_polyline(
        &[(1e9, 1e9), (2e9, 1e9)],
        &[Some(RED); 2],
        &[Some(RED); 2],
        false,
    );
    constraints.set_fixed(16, 0, &[1.0; 4]);
    assert_eq!(constraints.fixed_count(), before);
}

#[test]
fn the_rgba8_format_round_trips() {
    let mut constraints = Constraints::new(30, 20, 3).unwrap();
    constraints.draw_polyline(
        &[(2.0, 2.0), (28.0, 17.0), (5.0, 15.0)],
        &[Some([0.2, 0.4, 0.6, 1.0]); 3],
        &[Some(GREEN); 3],
        true,
    );
    let rgba = constraints.to_rgba8();
    let back = Constraints::from_rgba8(30, 20, &rgba).unwrap();
    assert_eq!(back.fixed_mask(), constraints.fixed_mask());
    assert_eq!(back.to_rgba8(), rgba);
    for (pixel, &fixed) in rgba.chunks(4).zip(constraints.fixed_mask()) {
        assert_eq!(pixel[3] == 255, fixed);
    }
}

#[test]
fn diffusing_a_curve_fills_both_sides_with_their_colours() {
    // A closed square, red inside and blue outside: after diffusion the inside is red and the
    // outside blue, as nothing else is fixed.
    let mut constraints = Constraints::new(40, 40, 3).unwrap();
    // Clockwise on screen (y down): east, south, west, north: the inside is on the right.
    let square = [(10.0, 10.0), (30.0, 10.0), (30.0, 30.0), (10.0, 30.0)];
    constraints.draw_polyline(&square, &[Some(BLUE); 4], &[Some(RED); 4], true);
    let solution = solve(&constraints, &SolveOptions::DEFAULT, None).unwrap();
    let at = |x: usize, y: usize| &solution.values[(y * 40 + x) * 3..][..3];
    assert!(
        (at(20, 20)[0] - 1.0).abs() < 1e-4 && at(20, 20)[2].abs() < 1e-4,
        "{:?}",
        at(20, 20)
    );
    assert!(
        (at(2, 2)[2] - 1.0).abs() < 1e-4 && at(2, 2)[0].abs() < 1e-4,
        "{:?}",
        at(2, 2)
    );
}
