//! The value of a track at a time: the keys around it, the easing of their segment, and the
//! interpolation of numbers (straight) or colours (in linear light).

use super::model::Key;
use crate::scene::Color;

/// A value that can be interpolated between two keys.
pub trait Interpolate: Copy {
    /// The value a fraction `s` of the way from `a` to `b`; `s` may leave `[0, 1]` where an
    /// easing overshoots.
    fn interpolate(a: Self, b: Self, s: f64) -> Self;
}

impl Interpolate for f64 {
    fn interpolate(a: f64, b: f64, s: f64) -> f64 {
        a + (b - a) * s
    }
}

impl Interpolate for Color {
    /// Each colour channel in linear light (the sRGB transfer function, IEC 61966-2-1), so that
    /// red to green passes through a yellow of the right brightness, not a muddy one; alpha
    /// straight. Overshoot beyond the keys' colours stops at black and full intensity, and
    /// alpha at 0 and 1.
    fn interpolate(a: Color, b: Color, s: f64) -> Color {
        let channel = |a: u8, b: u8| {
            let linear = f64::interpolate(srgb_to_linear(a), srgb_to_linear(b), s);
            linear_to_srgb(linear.clamp(0.0, 1.0))
        };
        let alpha = f64::interpolate(f64::from(a.a), f64::from(b.a), s);
        Color::rgba(
            channel(a.r, b.r),
            channel(a.g, b.g),
            channel(a.b, b.b),
            alpha.round().clamp(0.0, 255.0) as u8,
        )
    }
}

/// An 8-bit sRGB channel in linear light, `0..=1`.
pub fn srgb_to_linear(channel: u8) -> f64 {
    let c = f64::from(channel) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// A linear-light value in `0..=1` as the nearest 8-bit sRGB channel.
pub fn linear_to_srgb(linear: f64) -> u8 {
    let c = if linear <= 0.003_130_8 {
        linear * 12.92
    } else {
        1.055 * linear.powf(1.0 / 2.4) - 0.055
    };
    (c * 255.0).round().clamp(0.0, 255.0) as u8
}

/// The value of `keys` (in increasing time) at time `t`: the first key's value before it, the
/// last one's after it, and between keys `i` and `i + 1` the interpolation by key `i`'s easing
/// of `(t − tᵢ) / (tᵢ₊₁ − tᵢ)`. `None` only for no keys.
pub fn sample<T: Interpolate>(keys: &[Key<T>], t: f64) -> Option<T> {
    let first = keys.first()?;
    // The first key after t (keys are sorted); everything at or before t is behind it.
    let next = keys.partition_point(|key| key.time <= t);
    if next == 0 {
        return Some(first.value);
    }
    let Some(after) = keys.get(next) else {
        return keys.last().map(|key| key.value);
    };
    let before = &keys[next - 1];
    let span = after.time - before.time;
    let x = if span > 0.0 {
        (t - before.time) / span
    } else {
        1.0
    };
    let s = before.easing.apply(x);
    Some(T::interpolate(before.value, after.value, s))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::animation::Easing;

    fn keys() -> Vec<Key<f64>> {
        vec![
            Key::new(1.0, 10.0).with_easing(Easing::EaseInOut),
            Key::new(2.0, 20.0).with_easing(Easing::Hold),
            Key::new(3.0, 5.0),
            Key::new(5.0, 25.0),
        ]
    }

    #[test]
    fn before_the_first_key_and_after_the_last_the_value_holds() {
        let keys = keys();
        assert_eq!(sample(&keys, 0.0), Some(10.0));
        assert_eq!(sample(&keys, -3.0), Some(10.0));
        assert_eq!(sample(&keys, 5.0), Some(25.0));
        assert_eq!(sample(&keys, 80.0), Some(25.0));
        assert_eq!(sample::<f64>(&[], 1.0), None);
        assert_eq!(sample(&[Key::new(2.0, 7.0)], 0.5), Some(7.0));
    }

    #[test]
    fn keys_are_met_exactly_and_segments_follow_their_easing() {
        let keys = keys();
        for key in &keys {
            assert_eq!(sample(&keys, key.time), Some(key.value));
        }
        // ease-in-out is symmetric: half way in time is half way in value.
        assert!((sample(&keys, 1.5).unwrap() - 15.0).abs() < 1e-9);
        let x = 0.2;
        let expected = 10.0 + 10.0 * Easing::EaseInOut.apply(x);
        assert!((sample(&keys, 1.0 + x).unwrap() - expected).abs() < 1e-12);
        // Hold: 20 up to the next key, then that key's value.
        assert_eq!(sample(&keys, 2.0), Some(20.0));
        assert_eq!(sample(&keys, 2.999_999), Some(20.0));
        assert_eq!(sample(&keys, 3.0), Some(5.0));
        // Linear: a quarter of the way.
        assert!((sample(&keys, 3.5).unwrap() - 10.0).abs() < 1e-12);
    }

    #[test]
    fn colours_meet_in_linear_light() {
        let red = Color::rgb(255, 0, 0);
        let green = Color::rgb(0, 255, 0);
        let middle = Color::interpolate(red, green, 0.5);
        // Half of each in linear light is 0.5, sRGB 188 (not 128, the muddy mean of the codes).
        assert_eq!(middle, Color::rgb(188, 188, 0));
        assert_eq!(Color::interpolate(red, green, 0.0), red);
        assert_eq!(Color::interpolate(red, green, 1.0), green);
        for code in 0..=255u8 {
            assert_eq!(linear_to_srgb(srgb_to_linear(code)), code);
        }
        let faint = Color::interpolate(Color::rgba(0, 0, 0, 0), Color::rgba(0, 0, 0, 255), 0.5);
        assert_eq!(faint.a, 128);
        // Overshoot stops at the ends of the range.
        assert_eq!(Color::interpolate(red, green, 1.5), Color::rgb(0, 255, 0));
    }
}
