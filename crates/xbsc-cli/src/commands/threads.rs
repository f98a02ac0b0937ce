//! `--threads`: how many threads the diffusion solver may use (it solves the colour channels
//! side by side). Without it, rayon's default: `RAYON_NUM_THREADS`, or one per core. The
//! result is the same to the bit whatever the count.

use super::CliError;

/// The most threads `--threads` accepts.
pub const MAX_THREADS: u16 = 256;

#[derive(clap::Args, Clone, Debug)]
pub struct ThreadArgs {
    /// Threads for the diffusion solver, 1 to 256 [default: RAYON_NUM_THREADS, or one per
    /// core]. The picture is the same to the bit for any count; each thread solving a colour
    /// channel of its own needs memory of its own.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=i64::from(MAX_THREADS)))]
    pub threads: Option<u16>,
}

impl ThreadArgs {
    /// The threads a run will use.
    pub fn count(&self) -> usize {
        self.threads
            .map_or_else(rayon::current_num_threads, usize::from)
    }

    /// Runs `work` with the thread count asked for.
    pub fn run<T: Send>(
        &self,
        work: impl FnOnce() -> Result<T, CliError> + Send,
    ) -> Result<T, CliError> {
        let Some(threads) = self.threads else {
            return work();
        };
        rayon::ThreadPoolBuilder::new()
            .num_threads(usize::from(threads))
            .build()
            .map_err(|e| {
                CliError::new(format!(
                    "--threads {threads}: cannot start the threads: {e}"
                ))
            })?
            .install(work)
    }
}
