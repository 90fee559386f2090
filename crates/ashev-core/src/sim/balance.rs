//! The zero-ΔSOC iteration (docs/MODEL.md §11, ADVISOR's method for a fair HEV comparison): the initial SOC s
//! is iterated until the run ends where it started, f(s) = SOC_end(s) - s = 0 within the tolerance.
//!
//! Run 1 starts at the spec's `soc_initial` s₀. Run 2 starts at s₁ = s₀ + f(s₀), the SOC run 1 ended
//! at (one fixed-point step). From then on the secant through the last two runs,
//! s_{k+1} = s_k - f(s_k) (s_k - s_{k-1}) / (f(s_k) - f(s_{k-1})), falling back to the fixed-point step
//! where the two f are equal, every guess clamped to the allowed range of `soc_initial`
//! ([`SOC_INITIAL_RANGE`]). The first run with
//! |f| <= tolerance is the result, run once more to stream it to a sink that keeps rows (the search
//! runs stream nothing, and all but the first replay the ride's hand-overs from the first instead of
//! simulating the ride again: `run.rs`; for a sink that keeps nothing the search run's summary is the result); none within
//! `max_runs` runs is [`Error::NotBalanced`], never a silently unbalanced result.

use super::observe::Observer;
use super::prepare::Prepared;
use crate::error::{Error, Result};
use crate::powertrain::cars::SOC_INITIAL_RANGE;
use crate::powertrain::SocBalance;
use crate::record::{Sink, Summary};
use crate::scenario::SocBalanceSpec;

impl Prepared {
    /// The balanced run (see the module docs).
    pub(super) fn run_balanced(
        &self,
        spec: &SocBalanceSpec,
        sink: &mut dyn Sink,
        progress: Observer<'_>,
    ) -> Result<Summary> {
        let pt = self.powertrain.as_ref().ok_or_else(|| {
            Error::argument(
                "simulation.soc_balance",
                "set",
                "needs a parallel HEV (the loader refuses it elsewhere)",
            )
        })?;
        let start = pt.electric().map(|e| e.soc_initial()).ok_or_else(|| {
            Error::argument(
                "simulation.soc_balance",
                "set",
                "needs a parallel HEV, not the conventional car",
            )
        })?;
        let delta = |s: &Summary| s.powertrain.as_ref().map_or(f64::NAN, delta_of);
        let mut s = start;
        let mut last: Option<(f64, f64)> = None;
        let mut tape = None;
        for run in 1..=spec.max_runs {
            let restarted = pt
                .restarted_at_soc(s)
                .map_err(|inv| Error::argument("soc_initial", s, inv.message))?;
            // Only a run that balances is kept; the search runs stream nowhere. The first records the
            // ride's hand-overs, the others replay them (the ride does not depend on the SOC).
            let probe = match &tape {
                Some(t) => self.run_taped(Some(restarted.clone()), t, progress)?,
                None => {
                    let (probe, t) = self.run_taping(Some(restarted.clone()), progress)?;
                    tape = t;
                    probe
                }
            };
            let f = delta(&probe);
            if !f.is_finite() {
                return Err(Error::Diverged {
                    t_s: probe.run.duration_s,
                    channel: "SOC_end - SOC_start".into(),
                });
            }
            if f.abs() <= spec.tolerance {
                // The balanced run again, for a sink that keeps its rows (the same run: the same summary).
                let mut summary = if sink.keeps_rows() {
                    self.run_from(Some(restarted), sink, progress)?
                } else {
                    probe
                };
                if let Some(p) = summary.powertrain.as_mut() {
                    p.soc_balance = Some(SocBalance {
                        runs: run,
                        delta_soc: delta_of(p),
                        soc_initial: s,
                        tolerance: spec.tolerance,
                    });
                }
                return Ok(summary);
            }
            if run == spec.max_runs {
                return Err(Error::NotBalanced {
                    runs: run,
                    delta_soc: f,
                    soc_initial: s,
                    tolerance: spec.tolerance,
                });
            }
            let next = match last {
                Some((s0, f0)) if f != f0 => s - f * (s - s0) / (f - f0),
                _ => s + f,
            };
            last = Some((s, f));
            s = next.clamp(SOC_INITIAL_RANGE[0], SOC_INITIAL_RANGE[1]);
        }
        unreachable!("the loop returns on its last run (max_runs >= 2)")
    }
}

/// SOC at the end less SOC at the start (NaN without a battery).
fn delta_of(p: &crate::powertrain::PowertrainSummary) -> f64 {
    match (p.soc_end, p.soc_start) {
        (Some(e), Some(s)) => e - s,
        _ => f64::NAN,
    }
}
