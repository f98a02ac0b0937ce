//! Running the solver's kernels with the widest SIMD instructions the processor has.
//!
//! The kernels are plain loops that the compiler vectorises; compiled for the baseline x86-64
//! target they get 4-lane SSE2. [`wide`] runs a kernel compiled again with AVX2 (8 lanes) where
//! the processor has it, found at run time, so one binary runs everywhere. The arithmetic is
//! the same operations in the same order either way (no fused multiply-add), so the results
//! are identical to the bit. Elsewhere (WebAssembly with `simd128`, AArch64 with NEON) the
//! kernel runs as compiled.

/// Runs `kernel`, compiled for AVX2 when the processor has it. `kernel` should call
/// `#[inline(always)]` code, so that its whole body is compiled again.
#[inline(always)]
pub(crate) fn wide<R>(kernel: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2, checked just above.
            return unsafe { with_avx2(kernel) };
        }
    }
    kernel()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn with_avx2<R>(kernel: impl FnOnce() -> R) -> R {
    kernel()
}

/// `sum_j a_j b_j` with `LANES` partial sums, so that the loop vectorises (a single sum would
/// chain every addition on the one before): the `f32` rows of the multigrid passes (8 lanes,
/// [`crate::layout::row_dot`]) and the `f64` bands of [`crate::banded`] (4). The partial sums
/// are added in lane order after the tail, the same order on every target.
#[inline(always)]
pub(crate) fn lanes_dot<T, const LANES: usize>(a: &[T], b: &[T]) -> T
where
    T: Copy + Default + std::ops::Add<Output = T> + std::ops::Mul<Output = T> + std::iter::Sum,
{
    let mut partial = [T::default(); LANES];
    let (a_groups, b_groups) = (a.chunks_exact(LANES), b.chunks_exact(LANES));
    let tail: T = a_groups
        .remainder()
        .iter()
        .zip(b_groups.remainder())
        .map(|(&x, &y)| x * y)
        .sum();
    for (x, y) in a_groups.zip(b_groups) {
        for lane in 0..LANES {
            partial[lane] = partial[lane] + x[lane] * y[lane];
        }
    }
    tail + partial.into_iter().sum::<T>()
}
