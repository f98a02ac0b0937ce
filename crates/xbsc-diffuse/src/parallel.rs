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

/// `work()` on a thread of rayon's pool, where there are threads. A join from a thread of the
/// pool pushes its second half where the pool's other threads take it and runs the first at
/// once; from any other thread (the program's main thread) each join is queued into the pool
/// as a whole, and the caller sleeps until a pool thread has run it, a wake-up more each way.
/// A solve joins a few hundred times (the passes in bands, the hierarchy's levels); from the
/// main thread, the third channel of RGB in bands on two threads took as long as on one.
pub(crate) fn on_pool<R: Send>(work: impl FnOnce() -> R + Send) -> R {
    #[cfg(not(target_arch = "wasm32"))]
    {
        if threads() > 1 && rayon::current_thread_index().is_none() {
            return rayon::scope(|_| work());
        }
    }
    work()
}

/// `work()` with a second thread of the pool kept awake meanwhile, where there is one: it spins,
/// running any job it can take (`rayon::yield_now`), until `work` is done. For work that joins
/// two halves often with little between (a channel's passes in bands): a thread that has gone
/// to sleep wakes in tens of microseconds, many times a solve. `work` must join only leaf jobs
/// (jobs that join no further), on the calling thread: a thread waiting inside a job of its
/// own could take the spinner, which would then run until `work` is done, above the job it
/// waits in. The spinner returns at once when the thread running `work` takes it (while a join
/// of `work` waits), for the same reason.
pub(crate) fn keeping_the_pool_awake<R: Send>(work: impl FnOnce() -> R + Send) -> R {
    #[cfg(not(target_arch = "wasm32"))]
    {
        use std::sync::atomic::{AtomicBool, Ordering};
        if let (true, Some(worker)) = (threads() > 1, rayon::current_thread_index()) {
            let done = AtomicBool::new(false);
            return rayon::scope(|scope| {
                scope.spawn(|_| {
                    if rayon::current_thread_index() == Some(worker) {
                        return;
                    }
                    while !done.load(Ordering::Acquire) {
                        if rayon::yield_now() != Some(rayon::Yield::Executed) {
                            std::hint::spin_loop();
                        }
                    }
                });
                // Set however `work` ends, so that the spinner stops and a panic comes through.
                let _done = SetOnDrop(&done);
                work()
            });
        }
    }
    work()
}

/// Sets its flag when dropped.
#[cfg(not(target_arch = "wasm32"))]
struct SetOnDrop<'a>(&'a std::sync::atomic::AtomicBool);

#[cfg(not(target_arch = "wasm32"))]
impl Drop for SetOnDrop<'_> {
    fn drop(&mut self) {
        self.0.store(true, std::sync::atomic::Ordering::Release);
    }
}
