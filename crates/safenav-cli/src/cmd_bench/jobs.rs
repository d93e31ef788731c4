//! Running cases on a local rayon pool of `--jobs` threads, with a progress bar on stderr.

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

/// Maps `f` over `items` on `jobs` threads. The results are in `items`' order whatever the
/// scheduling (rayon's indexed `collect`), which is what makes the CSVs independent of `--jobs`.
/// The bar is drawn on stderr only when it is a terminal.
pub fn run_parallel<T, R, F>(items: &[T], jobs: usize, what: &str, f: F) -> Result<Vec<R>>
where
    T: Sync,
    R: Send,
    F: Fn(&T) -> R + Sync,
{
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .with_context(|| format!("cannot start {jobs} worker threads"))?;
    let bar = ProgressBar::with_draw_target(Some(items.len() as u64), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} runs")
    {
        bar.set_style(style);
    }
    bar.set_prefix(what.to_string());
    let results = pool.install(|| {
        items
            .par_iter()
            .map(|item| {
                let r = f(item);
                bar.inc(1);
                r
            })
            .collect()
    });
    bar.finish_and_clear();
    Ok(results)
}

/// `--jobs` default: the cores available to this process.
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
}
