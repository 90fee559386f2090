//! What another thread sees of a running run, and how it stops one: a step counter to show progress
//! and a flag to cancel (Ctrl-C in Python, a closed progress display). The loop looks at both every
//! [`CHECK_EVERY`] base steps, so a cancel takes effect within a few milliseconds of simulated work.

use crate::error::{Error, Result};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// The loop stores its step count and looks at the cancel flag when `n & (CHECK_EVERY - 1) == 0`.
pub const CHECK_EVERY: u64 = 4096;

/// The observer of one run; both parts are optional (`Observer::default()` watches nothing).
#[derive(Debug, Default, Clone, Copy)]
pub struct Observer<'a> {
    /// Base steps finished so far (stored every [`CHECK_EVERY`] steps and at the end; an HEV run with
    /// `soc_balance` counts on over its runs, up to `Prepared::progress_steps`).
    pub steps: Option<&'a AtomicU64>,
    /// When set, the run stops at its next check with [`Error::Cancelled`].
    pub cancel: Option<&'a AtomicBool>,
}

impl Observer<'_> {
    /// At step `n` of a run (time `t_s`, s) after `offset` steps of earlier runs: publish the count
    /// `offset + n` if this is a check step; an error if cancelled.
    #[inline]
    pub(super) fn at(&self, n: u64, offset: u64, t_s: f64) -> Result<()> {
        if n & (CHECK_EVERY - 1) != 0 {
            return Ok(());
        }
        if let Some(p) = self.steps {
            p.store(offset + n, Ordering::Relaxed);
        }
        match self.cancel {
            Some(c) if c.load(Ordering::Relaxed) => Err(Error::Cancelled { t_s }),
            _ => Ok(()),
        }
    }

    /// The run finished, `steps` counted in all.
    pub(super) fn done(&self, steps: u64) {
        if let Some(p) = self.steps {
            p.store(steps, Ordering::Relaxed);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::NullSink;
    use crate::scenario::load_any;
    use crate::sim::Prepared;

    #[test]
    fn a_cancelled_run_stops_at_its_first_check_and_says_when() {
        let s = load_any("builtin:ride_bump").unwrap();
        let v = &s.variants[1];
        let p = Prepared::new(&s.name, v, &s.base_dir).unwrap();
        let (steps, cancel) = (AtomicU64::new(0), AtomicBool::new(true));
        let obs = Observer {
            steps: Some(&steps),
            cancel: Some(&cancel),
        };
        match p.run_watched(&mut NullSink, obs) {
            Err(Error::Cancelled { t_s }) => assert_eq!(t_s, 0.0),
            other => panic!("expected a cancel, got {other:?}"),
        }
        // Not cancelled: it runs to the end and counts every step.
        cancel.store(false, Ordering::Relaxed);
        p.run_watched(&mut NullSink, obs).unwrap();
        assert_eq!(steps.load(Ordering::Relaxed), p.steps());
    }
}
