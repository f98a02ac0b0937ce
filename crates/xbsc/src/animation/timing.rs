//! Which frames a sequence has, and at which times.
//!
//! A looping animation of duration `D` at `F` fps has `D·F` frames at the times `k / F` (the
//! frame at `D` would be the first again); one that does not loop has `D·F + 1`, the last at
//! `D`. A part of it, `from` to `to` at some fps, has its frames at `from + k / fps` up to
//! `to`, with the same rule at the end: the end of a looping animation is left out.

use super::model::Animation;
use super::{MAX_DURATION, MAX_FPS};

/// `duration · fps` when it is a whole number (to a relative 1e-9, for decimal durations
/// such as 0.1 s at 30 fps), `None` otherwise.
pub fn whole_frames(duration: f64, fps: f64) -> Option<usize> {
    let frames = duration * fps;
    let whole = frames.round();
    (frames.is_finite() && whole >= 0.0 && (frames - whole).abs() <= 1e-9 * whole.max(1.0))
        .then_some(whole as usize)
}

/// The frames of a sequence: `count` frames at `from + k / fps`, `k` from 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timeline {
    pub from: f64,
    pub fps: f64,
    pub count: usize,
}

impl Timeline {
    /// Every frame of `animation` (assumed valid: a whole number of frames).
    pub fn of(animation: &Animation) -> Timeline {
        let frames = whole_frames(animation.duration, animation.fps).unwrap_or(0);
        Timeline {
            from: 0.0,
            fps: animation.fps,
            count: if animation.looping {
                frames.max(1)
            } else {
                frames + 1
            },
        }
    }

    /// The frames of `animation` from `from` to `to` seconds at `fps` (each `None`: the start,
    /// the end, the animation's own fps). Errors name the option's value and the range it
    /// must be in.
    pub fn between(
        animation: &Animation,
        from: Option<f64>,
        to: Option<f64>,
        fps: Option<f64>,
    ) -> Result<Timeline, String> {
        let duration = animation.duration;
        let from_value = from.unwrap_or(0.0);
        let to_value = to.unwrap_or(duration);
        let fps_value = fps.unwrap_or(animation.fps);
        if !(fps_value.is_finite() && fps_value > 0.0 && fps_value <= MAX_FPS) {
            return Err(format!(
                "the fps must be a number above 0 and at most {MAX_FPS}, got {fps_value}"
            ));
        }
        for (name, value) in [("start", from_value), ("end", to_value)] {
            if !(value.is_finite() && (0.0..=duration).contains(&value)) {
                return Err(format!(
                    "the {name} time must be from 0 to the animation's duration ({duration} s), got {value}"
                ));
            }
        }
        if from_value > to_value {
            return Err(format!(
                "the start time ({from_value} s) is after the end time ({to_value} s)"
            ));
        }
        debug_assert!(duration <= MAX_DURATION);
        let span = (to_value - from_value) * fps_value;
        let steps = match whole_frames(to_value - from_value, fps_value) {
            Some(steps) => {
                // The end of a looping animation is its first frame again.
                let loops_round = animation.looping && to_value == duration && steps > 0;
                if loops_round {
                    steps
                } else {
                    steps + 1
                }
            }
            None => span.floor() as usize + 1,
        };
        Ok(Timeline {
            from: from_value,
            fps: fps_value,
            count: steps,
        })
    }

    /// The time of frame `k`, seconds: `from + k / fps`, the same arithmetic for a frame alone
    /// and in a sequence.
    pub fn time(&self, k: usize) -> f64 {
        self.from + k as f64 / self.fps
    }

    pub fn times(&self) -> impl ExactSizeIterator<Item = f64> + '_ {
        (0..self.count).map(|k| self.time(k))
    }

    /// The time each frame shows, in seconds (`1 / fps`).
    pub fn frame_duration(&self) -> f64 {
        1.0 / self.fps
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn animation(duration: f64, fps: f64, looping: bool) -> Animation {
        Animation {
            fps,
            duration,
            looping,
            tracks: Vec::new(),
        }
    }

    #[test]
    fn a_loop_leaves_out_its_end_and_a_one_shot_ends_on_it() {
        let looping = Timeline::of(&animation(2.0, 24.0, true));
        assert_eq!(looping.count, 48);
        assert_eq!(looping.time(47), 47.0 / 24.0);
        let once = Timeline::of(&animation(2.0, 24.0, false));
        assert_eq!(once.count, 49);
        assert_eq!(once.time(48), 2.0);
        assert_eq!(whole_frames(0.1, 30.0), Some(3));
        assert_eq!(whole_frames(1.01, 24.0), None);
    }

    #[test]
    fn a_part_has_its_frames_from_start_to_end() {
        let a = animation(2.0, 24.0, true);
        let part = Timeline::between(&a, Some(0.5), Some(1.0), None).unwrap();
        assert_eq!(part.count, 13);
        assert_eq!(part.time(0), 0.5);
        assert_eq!(part.time(12), 1.0);
        let whole = Timeline::between(&a, None, None, None).unwrap();
        assert_eq!(whole, Timeline::of(&a));
        let single = Timeline::between(&a, Some(0.75), Some(0.75), None).unwrap();
        assert_eq!(single.count, 1);
        assert_eq!(single.time(0), 0.75);
        let odd = Timeline::between(&a, None, Some(1.0), Some(10.5)).unwrap();
        assert_eq!(odd.count, 11);
        assert!(Timeline::between(&a, Some(-1.0), None, None)
            .unwrap_err()
            .contains("start time"));
        assert!(Timeline::between(&a, Some(1.0), Some(0.5), None).is_err());
        assert!(Timeline::between(&a, None, None, Some(0.0)).is_err());
        assert!(Timeline::between(&a, None, Some(3.0), None).is_err());
    }
}
