//! Easings: how a segment between two keys is shaped.
//!
//! A cubic Bézier easing is CSS's `cubic-bezier(x1, y1, x2, y2)` (CSS Easing Functions Level 1,
//! §2.2; Lottie's key tangents are the same curve): the curve from `(0, 0)` to `(1, 1)` with
//! control points `(x1, y1)` and `(x2, y2)`,
//! `B(s) = 3(1−s)²s P1 + 3(1−s)s² P2 + s³ (1, 1)`, `s` in `[0, 1]`. The eased progress at
//! `x` is `B_y(s)` for the `s` with `B_x(s) = x`; with `x1, x2` in `[0, 1]` `B_x` is monotone,
//! so that `s` is unique. `y1` and `y2` may leave `[0, 1]`, for overshoot.

/// The largest `|y1|`, `|y2|` of a cubic Bézier easing: far beyond any overshoot an animator
/// uses, and small enough that an eased value stays within a few hundred times the keys' span.
pub const MAX_BEZIER_Y: f64 = 100.0;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Easing {
    /// Straight from one key's value to the next (the default).
    #[default]
    Linear,
    /// The key's value until the next key's time, then the next key's.
    Hold,
    /// CSS's `ease`: `cubic-bezier(0.25, 0.1, 0.25, 1)`.
    Ease,
    /// CSS's `ease-in`: `cubic-bezier(0.42, 0, 1, 1)`.
    EaseIn,
    /// CSS's `ease-out`: `cubic-bezier(0, 0, 0.58, 1)`.
    EaseOut,
    /// CSS's `ease-in-out`: `cubic-bezier(0.42, 0, 0.58, 1)`.
    EaseInOut,
    /// `[x1, y1, x2, y2]`, `x1, x2` in `[0, 1]`, `|y1|, |y2| <= MAX_BEZIER_Y`.
    CubicBezier([f64; 4]),
}

impl Easing {
    /// The named easings with their names in the format.
    pub const NAMED: [(&'static str, Easing); 6] = [
        ("linear", Easing::Linear),
        ("hold", Easing::Hold),
        ("ease", Easing::Ease),
        ("ease-in", Easing::EaseIn),
        ("ease-out", Easing::EaseOut),
        ("ease-in-out", Easing::EaseInOut),
    ];

    /// The name of a named easing; `None` for a Bézier given by its numbers.
    pub fn name(self) -> Option<&'static str> {
        Easing::NAMED
            .iter()
            .find(|(_, easing)| *easing == self)
            .map(|(name, _)| *name)
    }

    /// The control points `[x1, y1, x2, y2]` of a Bézier easing, named or not; `None` for
    /// linear and hold.
    pub fn control_points(self) -> Option<[f64; 4]> {
        match self {
            Easing::Linear | Easing::Hold => None,
            Easing::Ease => Some([0.25, 0.1, 0.25, 1.0]),
            Easing::EaseIn => Some([0.42, 0.0, 1.0, 1.0]),
            Easing::EaseOut => Some([0.0, 0.0, 0.58, 1.0]),
            Easing::EaseInOut => Some([0.42, 0.0, 0.58, 1.0]),
            Easing::CubicBezier(points) => Some(points),
        }
    }

    /// What is wrong with a Bézier's numbers, if anything.
    pub fn check(self) -> Result<(), String> {
        let Some([x1, y1, x2, y2]) = self.control_points() else {
            return Ok(());
        };
        for (name, x) in [("x1", x1), ("x2", x2)] {
            if !(x.is_finite() && (0.0..=1.0).contains(&x)) {
                return Err(format!(
                    "{name} of a cubic Bézier easing must be from 0 to 1 (time only moves forward), got {}",
                    crate::scene::validate::show(x)
                ));
            }
        }
        for (name, y) in [("y1", y1), ("y2", y2)] {
            if !(y.is_finite() && y.abs() <= MAX_BEZIER_Y) {
                return Err(format!(
                    "{name} of a cubic Bézier easing must be a finite number with |{name}| <= {MAX_BEZIER_Y}, got {}",
                    crate::scene::validate::show(y)
                ));
            }
        }
        Ok(())
    }

    /// The eased progress at `x` in `[0, 1]` (clamped there): 0 at 0 and 1 at 1 for every
    /// easing but [`Easing::Hold`], which is 0 below 1.
    pub fn apply(self, x: f64) -> f64 {
        let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
        match self {
            Easing::Linear => x,
            Easing::Hold => {
                if x >= 1.0 {
                    1.0
                } else {
                    0.0
                }
            }
            _ => match self.control_points() {
                Some([x1, y1, x2, y2]) => {
                    let s = solve_bezier_x(x1, x2, x);
                    bezier(y1, y2, s)
                }
                None => x,
            },
        }
    }
}

/// One coordinate of the easing curve: `3(1−s)²s a + 3(1−s)s² b + s³`.
fn bezier(a: f64, b: f64, s: f64) -> f64 {
    let u = 1.0 - s;
    3.0 * u * u * s * a + 3.0 * u * s * s * b + s * s * s
}

/// `d/ds` of [`bezier`]: `3(1−s)² a + 6(1−s)s (b − a) + 3s² (1 − b)`.
fn bezier_slope(a: f64, b: f64, s: f64) -> f64 {
    let u = 1.0 - s;
    3.0 * u * u * a + 6.0 * u * s * (b - a) + 3.0 * s * s * (1.0 - b)
}

/// The `s` in `[0, 1]` with `B_x(s) = x`, to 1e-12: Newton's method from `s = x`, each step
/// kept inside a bisection bracket (so a flat spot, `x1 = 0` or `x2 = 1`, cannot throw it out).
fn solve_bezier_x(x1: f64, x2: f64, x: f64) -> f64 {
    let (mut low, mut high) = (0.0_f64, 1.0_f64);
    let mut s = x;
    for _ in 0..100 {
        let error = bezier(x1, x2, s) - x;
        if error.abs() <= 1e-12 {
            return s;
        }
        if error < 0.0 {
            low = s;
        } else {
            high = s;
        }
        let slope = bezier_slope(x1, x2, s);
        let newton = s - error / slope;
        s = if slope > 1e-12 && newton > low && newton < high {
            newton
        } else {
            0.5 * (low + high)
        };
        if high - low <= 1e-15 {
            break;
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The curve at parameter `s`, from the Bernstein form directly: `(B_x(s), B_y(s))`.
    fn curve([x1, y1, x2, y2]: [f64; 4], s: f64) -> (f64, f64) {
        let u = 1.0 - s;
        let x = 3.0 * u * u * s * x1 + 3.0 * u * s * s * x2 + s.powi(3);
        let y = 3.0 * u * u * s * y1 + 3.0 * u * s * s * y2 + s.powi(3);
        (x, y)
    }

    #[test]
    fn every_bezier_easing_lies_on_its_curve() {
        let easings = [
            Easing::Ease,
            Easing::EaseIn,
            Easing::EaseOut,
            Easing::EaseInOut,
            Easing::CubicBezier([0.33, 0.0, 0.67, 1.0]),
            Easing::CubicBezier([0.3, -0.6, 0.7, 1.8]),
            Easing::CubicBezier([0.0, 0.0, 1.0, 1.0]),
            Easing::CubicBezier([1.0, 0.0, 0.0, 1.0]),
        ];
        for easing in easings {
            let points = easing.control_points().unwrap();
            for i in 0..=200 {
                let s = f64::from(i) / 200.0;
                let (x, y) = curve(points, s);
                let eased = easing.apply(x);
                assert!(
                    (eased - y).abs() < 1e-9,
                    "{easing:?} at x = {x}: {eased}, the curve says {y}"
                );
            }
            assert_eq!(easing.apply(0.0), 0.0);
            assert!((easing.apply(1.0) - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn the_named_curves_are_css_numbers() {
        assert_eq!(
            Easing::EaseInOut.control_points(),
            Some([0.42, 0.0, 0.58, 1.0])
        );
        assert_eq!(Easing::EaseIn.control_points(), Some([0.42, 0.0, 1.0, 1.0]));
        assert_eq!(
            Easing::EaseOut.control_points(),
            Some([0.0, 0.0, 0.58, 1.0])
        );
        assert_eq!(Easing::Ease.control_points(), Some([0.25, 0.1, 0.25, 1.0]));
    }

    #[test]
    fn ease_in_out_is_symmetric_and_known_values_hold() {
        // cubic-bezier(0.42, 0, 0.58, 1) is point-symmetric about (0.5, 0.5).
        for i in 0..=100 {
            let x = f64::from(i) / 100.0;
            let sum = Easing::EaseInOut.apply(x) + Easing::EaseInOut.apply(1.0 - x);
            assert!((sum - 1.0).abs() < 1e-9, "at {x}: {sum}");
        }
        assert!((Easing::EaseInOut.apply(0.5) - 0.5).abs() < 1e-12);
        // At s = 1/2: x = 3/8·0.42 + 3/8·0.58 + 1/8 = 1/2, y = 3/8 + 1/8 = 1/2; at s = 1/4,
        // x = 27/64·0.42 + 9/64·0.58 + 1/64 and y = 9/64 + 1/64 = 10/64.
        let x = 27.0 / 64.0 * 0.42 + 9.0 / 64.0 * 0.58 + 1.0 / 64.0;
        assert!((Easing::EaseInOut.apply(x) - 10.0 / 64.0).abs() < 1e-12);
        // ease-in at s = 1/2: x = 3/8·0.42 + 3/8 + 1/8, y = 3/8 + 1/8.
        let x = 3.0 / 8.0 * 0.42 + 0.5;
        assert!((Easing::EaseIn.apply(x) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn linear_and_hold() {
        for x in [0.0, 0.25, 0.999] {
            assert_eq!(Easing::Linear.apply(x), x);
            assert_eq!(Easing::Hold.apply(x), 0.0);
        }
        assert_eq!(Easing::Hold.apply(1.0), 1.0);
        // The Bézier with control points on the diagonal is the identity.
        let diagonal = Easing::CubicBezier([1.0 / 3.0, 1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0]);
        for i in 0..=50 {
            let x = f64::from(i) / 50.0;
            assert!((diagonal.apply(x) - x).abs() < 1e-12);
        }
    }

    #[test]
    fn overshoot_leaves_the_unit_range_and_bad_numbers_are_named() {
        let back = Easing::CubicBezier([0.3, -0.6, 0.7, 1.8]);
        let values: Vec<f64> = (0..=100)
            .map(|i| back.apply(f64::from(i) / 100.0))
            .collect();
        assert!(values.iter().any(|&v| v < 0.0) && values.iter().any(|&v| v > 1.0));
        assert!(back.check().is_ok());
        let error = Easing::CubicBezier([1.2, 0.0, 0.5, 1.0])
            .check()
            .unwrap_err();
        assert!(
            error.starts_with("x1 of a cubic Bézier easing must be from 0 to 1"),
            "{error}"
        );
        let error = Easing::CubicBezier([0.2, f64::NAN, 0.5, 1.0])
            .check()
            .unwrap_err();
        assert!(error.starts_with("y1"), "{error}");
    }
}
