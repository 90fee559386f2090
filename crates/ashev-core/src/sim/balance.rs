//! The zero-ΔSOC search (docs/MODEL.md §11, ADVISOR's fair HEV comparison): the initial SOC x is searched
//! until the run ends where it started, f(x) = SOC_end(x) - x = 0 within the tolerance.
//!
//! The search is [`numerics::bracket`](crate::numerics::bracket): from the spec's `soc_initial` the
//! fixed-point step (the next run starts where the last ended), expanded by secant steps inside the
//! allowed band of `soc_initial` ([`SOC_INITIAL_RANGE`]) until ΔSOC changes sign, then Illinois regula
//! falsi on the bracket. A bracket narrower than the tolerance whose two ends both miss it is a jump
//! across zero (a rule-based controller switching): `on_jump: error` reports both sides, `nearest`
//! takes the side nearer zero. One sign over the whole band, or the runs used up, is
//! [`Error::NotBalanced`] with the runs that show it, never a silently unbalanced result.
//!
//! Every run counts against the step budget (`simulation.max_steps`): at most `max_steps / steps` runs,
//! the re-run that streams the result to a sink keeping rows included. The search runs stream nothing,
//! and all but the first replay the ride's hand-overs from the first instead of simulating the ride
//! again (`run.rs`); for a sink that keeps nothing the search run's summary is the result. Progress
//! counts the steps of all runs: run k's step n is `(k - 1) steps + n` of [`Prepared::progress_steps`].

use super::observe::Observer;
use super::prepare::Prepared;
use crate::error::{BalanceEnd, Error, Result};
use crate::numerics::bracket::{find_zero, Found, Point, ZeroSearch};
use crate::powertrain::cars::SOC_INITIAL_RANGE;
use crate::powertrain::{Powertrain, SocBalance};
use crate::record::{Sink, Summary};
use crate::scenario::{OnJump, SocBalanceSpec};

const KNOB: &str = "SOC_start";

impl Prepared {
    /// Most runs the balance may make and why that many: `max_runs`, or fewer where the step budget
    /// allows fewer (`rerun`: one more run streams the result to a sink keeping rows).
    pub(super) fn balance_runs(&self, spec: &SocBalanceSpec, rerun: bool) -> (u32, String) {
        let by_budget = (self.max_steps / self.steps.max(1)).saturating_sub(rerun as u64);
        if by_budget < spec.max_runs as u64 {
            let n = by_budget as u32;
            (
                n,
                format!(
                    "the step budget (simulation.max_steps = {}, {} steps a run{}) allows",
                    self.max_steps,
                    self.steps,
                    if rerun {
                        ", one kept for the run streamed"
                    } else {
                        ""
                    }
                ),
            )
        } else {
            (
                spec.max_runs,
                format!("simulation.soc_balance.max_runs = {}", spec.max_runs),
            )
        }
    }

    /// Base steps all runs of [`Prepared::run`] make at most (the balance's runs included): the total the
    /// progress count runs to.
    pub fn progress_steps(&self) -> u64 {
        match &self.soc_balance {
            Some(spec) => self.steps * (self.balance_runs(spec, true).0 as u64 + 1).max(1),
            None => self.steps,
        }
    }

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
        let rerun = sink.keeps_rows();
        let (most, limit) = self.balance_runs(spec, rerun);
        let restart = |s: f64| -> Result<Powertrain> {
            pt.restarted_at_soc(s)
                .map_err(|inv| Error::argument("soc_initial", s, inv.message))
        };
        // Each run's summary by its start, the last one kept (the result is one of the last runs).
        let mut runs: Vec<(f64, Summary)> = Vec::new();
        let mut tape = None;
        let search = ZeroSearch {
            band: SOC_INITIAL_RANGE,
            f_tol: spec.tolerance,
            x_tol: spec.tolerance,
            gain: 1.0,
            max_evals: most,
        };
        let found = find_zero(&search, start, |s| -> Result<f64> {
            let offset = runs.len() as u64 * self.steps;
            let p = restart(s)?;
            // The first run records the ride's hand-overs, the others replay them (the ride does not
            // depend on the SOC).
            let probe = match &tape {
                Some(t) => self.run_taped(Some(p), t, progress, offset)?,
                None => {
                    let (probe, t) = self.run_taping(Some(p), progress, offset)?;
                    tape = t;
                    probe
                }
            };
            let f = probe.powertrain.as_ref().map_or(f64::NAN, delta_of);
            if !f.is_finite() {
                return Err(Error::Diverged {
                    t_s: probe.run.duration_s,
                    channel: "SOC_end - SOC_start".into(),
                });
            }
            runs.push((s, probe));
            Ok(f)
        })?;
        let evals = found.evals();
        let not_balanced = |ended| Error::NotBalanced {
            runs: evals,
            tolerance: spec.tolerance,
            ended,
        };
        let pair = |p: Point| [p.x, p.f];
        let (at, jump) = match found {
            Found::Zero { at, .. } => (at, None),
            Found::Jump { below, above, .. } => match spec.on_jump {
                OnJump::Nearest => {
                    let near = if below.f.abs() <= above.f.abs() {
                        below
                    } else {
                        above
                    };
                    (near, Some([pair(below), pair(above)]))
                }
                OnJump::Error => {
                    return Err(not_balanced(BalanceEnd::Jump {
                        knob: KNOB,
                        below: pair(below),
                        above: pair(above),
                    }))
                }
            },
            Found::NoSignChange { low, high, .. } => {
                return Err(not_balanced(BalanceEnd::NoSignChange {
                    knob: KNOB,
                    low: pair(low),
                    high: pair(high),
                }))
            }
            Found::OutOfEvals { last, .. } => {
                return Err(not_balanced(BalanceEnd::OutOfRuns {
                    knob: KNOB,
                    last: pair(last),
                    limit,
                }))
            }
        };
        let probe = runs
            .into_iter()
            .rev()
            .find(|(s, _)| *s == at.x)
            .map(|(_, sm)| sm)
            .ok_or_else(|| Error::argument("soc_initial", at.x, "no run started there"))?;
        // The balanced run again, for a sink that keeps its rows (the same run: the same summary).
        let mut summary = if rerun {
            self.run_with_offset(
                Some(restart(at.x)?),
                sink,
                progress,
                evals as u64 * self.steps,
            )?
        } else {
            probe
        };
        progress.done(self.progress_steps());
        if let Some(p) = summary.powertrain.as_mut() {
            p.soc_balance = Some(SocBalance {
                runs: evals,
                delta_soc: delta_of(p),
                soc_initial: at.x,
                tolerance: spec.tolerance,
                jump,
            });
        }
        Ok(summary)
    }
}

/// SOC at the end less SOC at the start (NaN without a battery).
fn delta_of(p: &crate::powertrain::PowertrainSummary) -> f64 {
    match (p.soc_end, p.soc_start) {
        (Some(e), Some(s)) => e - s,
        _ => f64::NAN,
    }
}
