//! The per-stroke summaries of the scale benchmarks time each stage outside criterion.

use std::time::{Duration, Instant};

/// The shortest of five runs of `work`: the figure least disturbed by the rest of the machine.
pub fn best_of_five(work: &dyn Fn()) -> Duration {
    (0..5)
        .map(|_| {
            let start = Instant::now();
            work();
            start.elapsed()
        })
        .min()
        .unwrap_or_default()
}
