//! Work on several threads where there are: rayon's pool on native builds, one thread in
//! WebAssembly. Every caller's result is the same to the bit for any thread count.

/// The threads a solve may use: rayon's pool (`RAYON_NUM_THREADS`, or the pool a caller
/// installs), one in WebAssembly.
pub(crate) fn threads() -> usize {
    #[cfg(not(target_arch = "wasm32"))]
    {
        rayon::current_num_threads()
    }
    #[cfg(target_arch = "wasm32")]
    {
        1
    }
}

/// `work(item)` for every item, on several threads where there are.
pub(crate) fn for_each_mut<T: Send>(items: &mut [T], work: impl Fn(&mut T) + Sync) {
    #[cfg(not(target_arch = "wasm32"))]
    {
        use rayon::prelude::*;
        if items.len() > 1 && threads() > 1 {
            items.par_iter_mut().for_each(&work);
            return;
        }
    }
    items.iter_mut().for_each(work);
}

/// `(a(), b())`, side by side where there are threads.
pub(crate) fn join<A: Send, B: Send>(
    a: impl FnOnce() -> A + Send,
    b: impl FnOnce() -> B + Send,
) -> (A, B) {
    #[cfg(not(target_arch = "wasm32"))]
    {
        if threads() > 1 {
            return rayon::join(a, b);
        }
    }
    (a(), b())
}
