//! Many independent jobs (prepared variants to build or run) on N threads: the one pool of the CLI and
//! of the Python bindings.
//!
//! [`map`] runs a function on every item on a local [`rayon::ThreadPool`] of at most N threads (never
//! the global pool, so `--threads N` / `threads=N` is what runs), returns the results in item order,
//! and turns a panic in one item into that item's [`Panicked`] without stopping the others. Each item's
//! result depends on the item only, so the results are the same, bit for bit, for every N.

use rayon::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// A job that panicked instead of returning, with the panic's message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Panicked {
    /// The panic payload if it was a string, else a placeholder.
    pub message: String,
}

impl std::fmt::Display for Panicked {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the job panicked: {}", self.message)
    }
}

impl std::error::Error for Panicked {}

/// `f` of every item on at most `threads` worker threads (at least 1; no more threads than items), in
/// item order. With one thread, or one item, `f` runs on the calling thread. If the pool cannot be
/// started the items run on the calling thread too (same results, one at a time).
pub fn map<T, R, F>(items: &[T], threads: usize, f: F) -> Vec<Result<R, Panicked>>
where
    T: Sync,
    R: Send,
    F: Fn(&T) -> R + Sync,
{
    let one = |x: &T| catch_unwind(AssertUnwindSafe(|| f(x))).map_err(panicked);
    let threads = threads.min(items.len());
    if threads <= 1 {
        return items.iter().map(one).collect();
    }
    match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(pool) => pool.install(|| items.par_iter().map(one).collect()),
        Err(_) => items.iter().map(one).collect(),
    }
}

/// The message of a panic payload.
fn panicked(payload: Box<dyn std::any::Any + Send>) -> Panicked {
    let message = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(a panic without a message)".to_string());
    Panicked { message }
}
