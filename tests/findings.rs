//! The six findings of the study (docs/MODEL.md §14), each measured on the shipped scenarios `bumpy_ece.yaml`
//! (disturbance I: bumps at ECE-15, cold start) and `random_80.yaml` (disturbance II: ISO 8608 class C at
//! 80 km/h, hot start), in their four variants {conventional, hev} × {passive, active}.
//!
//! Each variant is run once (all eight in parallel, into a [`MemorySink`] at the shipped output decimation
//! of 10, i.e. 100 Hz channels) and the figures are computed once ([`figures`]); each test checks the
//! measured direction and a margin. The margins were chosen from the values measured when this file was
//! written (quoted in each test, "measured"), with headroom. Where ashev disagrees with the study, the test
//! asserts what ashev measures and says so; docs/REPRODUCTION.md explains why.
//!
//! `cargo test --release -p ashev-core --test findings -- --nocapture` prints the findings table
//! (`findings_table`); docs/reproduce.sh runs exactly that.

use ashev_core::record::{MemorySink, Summary};
use ashev_core::scenario;
use ashev_core::sim::Prepared;
use rustfft::num_complex::Complex;
use rustfft::FftPlanner;
use std::path::Path;
use std::sync::OnceLock;

const SCENARIOS: [&str; 2] = ["bumpy_ece", "random_80"];
const VEHICLES: [&str; 2] = ["conventional", "hev"];
const VARIANTS: [&str; 4] = [
    "conventional_passive",
    "conventional_active",
    "hev_passive",
    "hev_active",
];

/// Frequency above which a torque counts as "high-frequency" (finding 5), Hz.
const HF_HZ: f64 = 2.0;

struct Run {
    summary: Summary,
    sink: MemorySink,
}

impl Run {
    fn col(&self, name: &str) -> &[f64] {
        self.sink
            .column(name)
            .unwrap_or_else(|| panic!("no channel {name}"))
    }
    /// Channel sample rate, Hz.
    fn fs_hz(&self) -> f64 {
        let t = self.col("time_s");
        1.0 / (t[1] - t[0])
    }
}

/// The eight runs.
fn runs() -> &'static Vec<(String, String, Run)> {
    static RUNS: OnceLock<Vec<(String, String, Run)>> = OnceLock::new();
    RUNS.get_or_init(|| {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
        let mut jobs = Vec::new();
        for name in SCENARIOS {
            let s =
                scenario::load(dir.join(format!("{name}.yaml"))).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(s.name, name);
            for variant in VARIANTS {
                let mut v = s
                    .variants
                    .iter()
                    .find(|v| v.name == variant)
                    .unwrap_or_else(|| panic!("{name} has no variant {variant}"))
                    .clone();
                // 100 Hz channels: enough for the 2 Hz band and the wheel-hop (11 Hz) content.
                v.spec.simulation.output_decimation = 10;
                // The findings compare passive and active from the paper's common initial SOC (a
                // paired run); the shipped HEV variants' zero-ΔSOC iteration starts each at its own
                // balanced SOC, which docs/REPRODUCTION.md compares separately (issue 13).
                v.spec.simulation.soc_balance = None;
                jobs.push((s.name.clone(), v, s.base_dir.clone()));
            }
        }
        std::thread::scope(|scope| {
            let handles: Vec<_> = jobs
                .iter()
                .map(|(s, v, dir)| {
                    scope.spawn(move || {
                        let p = Prepared::new(s, v, dir).unwrap_or_else(|e| panic!("{e}"));
                        let mut sink = MemorySink::default();
                        let summary = p.run(&mut sink).unwrap_or_else(|e| panic!("{e}"));
                        (s.clone(), v.name.clone(), Run { summary, sink })
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        })
    })
}

fn run(scenario: &str, variant: &str) -> &'static Run {
    &runs()
        .iter()
        .find(|(s, v, _)| s == scenario && v == variant)
        .unwrap_or_else(|| panic!("no run {scenario}/{variant}"))
        .2
}

// ---------------------------------------------------------------------------------------------------
// Signal statistics

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn diff(a: &[f64], b: &[f64]) -> Vec<f64> {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

/// RMS of the part of `x` (sampled at `fs_hz`) above `f_lo_hz`: the first sample (written before the first
/// powertrain step) dropped, the least-squares line removed, a Hann window applied, and the band power of
/// the FFT scaled by the window's power (Parseval).
fn band_rms(x: &[f64], fs_hz: f64, f_lo_hz: f64) -> f64 {
    let x = &x[1..];
    let n = x.len();
    let nf = n as f64;
    let tm = (nf - 1.0) / 2.0;
    let xm = mean(x);
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, v) in x.iter().enumerate() {
        sxy += (i as f64 - tm) * (v - xm);
        sxx += (i as f64 - tm).powi(2);
    }
    let slope = sxy / sxx;
    let mut w2 = 0.0;
    let mut buf: Vec<Complex<f64>> = x
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let w = 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / (nf - 1.0)).cos();
            w2 += w * w;
            Complex::new((v - xm - slope * (i as f64 - tm)) * w, 0.0)
        })
        .collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buf);
    let df = fs_hz / nf;
    let s: f64 = (1..n)
        .filter(|k| (*k).min(n - k) as f64 * df > f_lo_hz)
        .map(|k| buf[k].norm_sqr())
        .sum();
    (s / (nf * w2)).sqrt()
}

/// Mean of channel `x` over the samples where the cycle speed is within 0.05 m/s of `kmh` (the
/// constant-speed segments of the cycle at that speed; ramps pass through in a sample or two).
fn mean_at_speed(r: &Run, x: &str, kmh: f64) -> f64 {
    let v = r.col("speed_m_per_s");
    let sel: Vec<f64> = v
        .iter()
        .zip(r.col(x))
        .filter(|(v, _)| (**v - kmh / 3.6).abs() < 0.05)
        .map(|(_, x)| *x)
        .collect();
    assert!(sel.len() > 100, "too few samples at {kmh} km/h");
    mean(&sel)
}

/// SOC ripple, 1/s: the SOC rate d(SOC)/dt (first difference of the channel × sample rate) minus its
/// centred 1 s moving average (a high-pass at about 1 Hz), RMS over the cruise samples: after the first 5 s,
/// with the cycle speed positive and constant from 2 s before to 0.5 s after the sample, so that the
/// cycle's own transients (launches, gear changes, braking) and the powertrain's settling after them are
/// left out. Returns (ripple, number of samples).
fn soc_ripple(r: &Run) -> (f64, usize) {
    let fs = r.fs_hz();
    let v = r.col("speed_m_per_s");
    let rate: Vec<f64> = r
        .col("soc")
        .windows(2)
        .map(|w| (w[1] - w[0]) * fs)
        .collect();
    let h = (0.5 * fs).round() as usize;
    let back = (2.0 * fs).round() as usize;
    let start = ((5.0 * fs) as usize).max(back + 1);
    let (mut acc, mut n) = (0.0, 0);
    for i in start..rate.len().saturating_sub(h) {
        let cruise = v[i - back] > 0.1 && v[i - back..=i + h].iter().all(|s| *s == v[i]);
        if cruise {
            let ma = mean(&rate[i - h..=i + h]);
            acc += (rate[i] - ma).powi(2);
            n += 1;
        }
    }
    assert!(n > 100, "too few cruise samples");
    ((acc / n as f64).sqrt(), n)
}

// ---------------------------------------------------------------------------------------------------
// The figures

/// Finding 1, per vehicle on Bumpy-ECE.
struct Ride {
    bounce: [f64; 2],
    pitch: [f64; 2],
}

/// Finding 3, per (scenario, vehicle): relative increases active vs passive.
struct Cost {
    /// Fuel, g (HEV: SOC-corrected at a common rate, see [`fuel_corrected_pair`]), [passive, active].
    fuel_g: [f64; 2],
    /// Fuel increase per km, g/km.
    dfuel_g_per_km: f64,
    /// The summary's own SOC-corrected L/100 km, [passive, active].
    summary_corrected_l_per_100km: [f64; 2],
    /// Tailpipe HC, CO, NOx g/km, [passive, active] each.
    emissions: [[f64; 2]; 3],
}

impl Cost {
    fn dfuel_rel(&self) -> f64 {
        self.fuel_g[1] / self.fuel_g[0] - 1.0
    }
    fn demis_rel(&self, k: usize) -> f64 {
        self.emissions[k][1] / self.emissions[k][0] - 1.0
    }
}

/// Finding 5, per scenario.
struct Torque {
    /// HF RMS (> [`HF_HZ`]) of the AS's share of the engine torque demand (active − passive), N·m:
    /// [conventional, hev].
    demand_hf: [f64; 2],
    /// The same for the delivered engine torque, N·m.
    delivered_hf: [f64; 2],
    /// Mean delivered engine torque, active − passive, N·m.
    mean_shift: [f64; 2],
    /// Shortage energy, active − passive, J.
    dshortage_j: [f64; 2],
    /// AS supply energy, J.
    as_energy_j: f64,
}

struct Figures {
    hev_controller: String,
    ride: [Ride; 2],
    /// Finding 2: mean AS supply power on Bumpy-ECE's 15, 32 and 50 km/h segments, W.
    as_bumpy_at: [f64; 3],
    /// Mean positive AS power over the whole run, W: [bumpy_ece, random_80].
    as_mean: [f64; 2],
    /// Peak AS supply power, W: [bumpy_ece, random_80].
    as_peak: [f64; 2],
    /// AS energy per distance, J/m: [bumpy_ece, random_80].
    as_per_m: [f64; 2],
    /// Finding 3: [scenario][vehicle].
    cost: [[Cost; 2]; 2],
    /// Finding 4: tailpipe HC and CO g/km of the cold Bumpy-ECE runs over the hot Random-Constant runs,
    /// smallest over the four variants: [HC, CO].
    cold_over_hot_min: [f64; 2],
    /// Finding 5: [scenario].
    torque: [Torque; 2],
    /// Finding 6: SOC ripple of the HEV, [scenario][passive, active], 1/s.
    soc_ripple: [[f64; 2]; 2],
}

/// The HEV's fuel of a passive/active pair, each corrected for its SOC change at one common rate (g per
/// unit of SOC): the pair's total correction over its total SOC change. The summary's own correction uses
/// each run's mean engine and charge-path efficiencies, which differ between the two runs by more than the
/// effect of the AS when the SOC moves a lot (Random-Constant); a common rate compares like with like.
fn fuel_corrected_pair(p: &Summary, a: &Summary) -> [f64; 2] {
    let dsoc = |s: &Summary| s.pt().soc_start.unwrap() - s.pt().soc_end.unwrap();
    let (dp, da) = (dsoc(p), dsoc(a));
    let rate = if (dp + da).abs() > 1e-9 {
        (p.pt().soc_correction_fuel_g + a.pt().soc_correction_fuel_g) / (dp + da)
    } else {
        0.0
    };
    [p.pt().fuel_g + rate * dp, a.pt().fuel_g + rate * da]
}

fn figures() -> &'static Figures {
    static FIGURES: OnceLock<Figures> = OnceLock::new();
    FIGURES.get_or_init(|| {
        let pair = |s: &str, veh: &str| {
            (
                run(s, &format!("{veh}_passive")),
                run(s, &format!("{veh}_active")),
            )
        };
        let ride = VEHICLES.map(|veh| {
            let (p, a) = pair("bumpy_ece", veh);
            Ride {
                bounce: [p, a].map(|r| r.summary.ride().bounce_acc_rms_m_per_s2),
                pitch: [p, a].map(|r| r.summary.ride().pitch_acc_rms_rad_per_s2),
            }
        });
        let bumpy = run("bumpy_ece", "conventional_active");
        let as_bumpy_at =
            [15.0, 32.0, 50.0].map(|kmh| mean_at_speed(bumpy, "as_supply_power_w", kmh));
        let active = SCENARIOS.map(|s| run(s, "conventional_active"));
        let as_mean = active.map(|r| r.summary.active().mean_positive_power_w);
        let as_peak = active.map(|r| r.summary.active().peak_power_w);
        let as_per_m = active.map(|r| r.summary.active().energy_j / r.summary.run.distance_m);
        let cost = SCENARIOS.map(|s| {
            VEHICLES.map(|veh| {
                let (p, a) = pair(s, veh);
                let (ps, as_) = (&p.summary, &a.summary);
                let fuel_g = if veh == "hev" {
                    fuel_corrected_pair(ps, as_)
                } else {
                    [ps.pt().fuel_g, as_.pt().fuel_g]
                };
                let e = |f: fn(&Summary) -> f64| [f(ps), f(as_)];
                Cost {
                    fuel_g,
                    dfuel_g_per_km: (fuel_g[1] - fuel_g[0]) / ps.pt().distance_km,
                    summary_corrected_l_per_100km: e(|s| s.pt().fuel_l_per_100km_soc_corrected),
                    emissions: [
                        e(|s| s.pt().hc_g_per_km),
                        e(|s| s.pt().co_g_per_km),
                        e(|s| s.pt().nox_g_per_km),
                    ],
                }
            })
        });
        let cold_over_hot_min = [0usize, 1].map(|k| {
            VARIANTS
                .iter()
                .map(|v| {
                    let g = |s: &str| {
                        let pt = run(s, v).summary.pt();
                        [pt.hc_g_per_km, pt.co_g_per_km][k]
                    };
                    g("bumpy_ece") / g("random_80")
                })
                .fold(f64::INFINITY, f64::min)
        });
        let torque = SCENARIOS.map(|s| {
            let hf = |ch: &str| {
                VEHICLES.map(|veh| {
                    let (p, a) = pair(s, veh);
                    band_rms(&diff(a.col(ch), p.col(ch)), a.fs_hz(), HF_HZ)
                })
            };
            Torque {
                demand_hf: hf("engine_torque_demand_n_m"),
                delivered_hf: hf("engine_torque_n_m"),
                mean_shift: VEHICLES.map(|veh| {
                    let (p, a) = pair(s, veh);
                    mean(&a.col("engine_torque_n_m")[1..]) - mean(&p.col("engine_torque_n_m")[1..])
                }),
                dshortage_j: VEHICLES.map(|veh| {
                    let (p, a) = pair(s, veh);
                    a.summary.pt().shortage_energy_j - p.summary.pt().shortage_energy_j
                }),
                as_energy_j: run(s, "conventional_active").summary.active().energy_j,
            }
        });
        let soc_ripple = SCENARIOS.map(|s| {
            let (p, a) = pair(s, "hev");
            [soc_ripple(p).0, soc_ripple(a).0]
        });
        Figures {
            hev_controller: run("bumpy_ece", "hev_active")
                .summary
                .run
                .powertrain
                .clone(),
            ride,
            as_bumpy_at,
            as_mean,
            as_peak,
            as_per_m,
            cost,
            cold_over_hot_min,
            torque,
            soc_ripple,
        }
    })
}

fn pct(x: f64) -> String {
    format!("{:+.3} %", 100.0 * x)
}

/// Prints the findings table (run with `--nocapture`; docs/reproduce.sh does).
#[test]
#[ignore = "a report, not a check: run with --ignored --nocapture"]
fn findings_table() {
    let f = figures();
    println!("\n## Findings as measured (tests/findings.rs)\n");
    println!("HEV powertrain: {}\n", f.hev_controller);
    println!("| # | figure | conventional | HEV |\n|---|---|---|---|");
    for (k, name) in ["bounce acc RMS, m/s²", "pitch acc RMS, rad/s²"]
        .iter()
        .enumerate()
    {
        let cell = |r: &Ride| {
            let v = if k == 0 { r.bounce } else { r.pitch };
            format!("{:.4} → {:.4} ({})", v[0], v[1], pct(v[1] / v[0] - 1.0))
        };
        println!(
            "| 1 | Bumpy-ECE {name}, passive → active | {} | {} |",
            cell(&f.ride[0]),
            cell(&f.ride[1])
        );
    }
    println!(
        "| 2 | Bumpy-ECE mean AS supply power at 15 / 32 / 50 km/h, W | {:.2} / {:.2} / {:.2} (50/15: ×{:.1}) | same ride |",
        f.as_bumpy_at[0],
        f.as_bumpy_at[1],
        f.as_bumpy_at[2],
        f.as_bumpy_at[2] / f.as_bumpy_at[0]
    );
    println!(
        "| 2 | mean positive AS power Bumpy-ECE / Random-Constant, W | {:.2} / {:.2} | same ride |",
        f.as_mean[0], f.as_mean[1]
    );
    println!(
        "| 2 | peak AS power Bumpy-ECE / Random-Constant, W | {:.1} / {:.1} | same ride |",
        f.as_peak[0], f.as_peak[1]
    );
    println!(
        "| 2 | AS energy per distance Bumpy-ECE / Random-Constant, J/m | {:.3} / {:.3} | same ride |",
        f.as_per_m[0], f.as_per_m[1]
    );
    for (si, s) in ["Bumpy-ECE", "Random-Constant"].iter().enumerate() {
        let c = &f.cost[si];
        println!(
            "| 3 | {s} fuel, active vs passive (HEV: SOC-corrected at a common rate) | {} ({:+.4} g/km) | {} ({:+.4} g/km) |",
            pct(c[0].dfuel_rel()),
            c[0].dfuel_g_per_km,
            pct(c[1].dfuel_rel()),
            c[1].dfuel_g_per_km
        );
        println!(
            "| 3 | {s} SOC-corrected fuel of the summaries, L/100 km | {:.4} → {:.4} | {:.4} → {:.4} ({}) |",
            c[0].summary_corrected_l_per_100km[0],
            c[0].summary_corrected_l_per_100km[1],
            c[1].summary_corrected_l_per_100km[0],
            c[1].summary_corrected_l_per_100km[1],
            pct(c[1].summary_corrected_l_per_100km[1] / c[1].summary_corrected_l_per_100km[0] - 1.0)
        );
        for (k, gas) in ["HC", "CO", "NOx"].iter().enumerate() {
            println!(
                "| 3 | {s} tailpipe {gas}, active vs passive | {} | {} |",
                pct(c[0].demis_rel(k)),
                pct(c[1].demis_rel(k))
            );
        }
    }
    println!(
        "| 4 | tailpipe g/km cold Bumpy-ECE ÷ hot Random-Constant, smallest of the 4 variants | HC ×{:.1} | CO ×{:.1} |",
        f.cold_over_hot_min[0], f.cold_over_hot_min[1]
    );
    for (si, s) in ["Bumpy-ECE", "Random-Constant"].iter().enumerate() {
        let t = &f.torque[si];
        println!(
            "| 5 | {s} engine torque demand > {HF_HZ} Hz RMS of (active − passive), N·m | {:.5} | {:.5} |",
            t.demand_hf[0], t.demand_hf[1]
        );
        println!(
            "| 5 | {s} delivered engine torque > {HF_HZ} Hz RMS of (active − passive), N·m | {:.5} | {:.5} |",
            t.delivered_hf[0], t.delivered_hf[1]
        );
        println!(
            "| 5 | {s} mean delivered engine torque, active − passive, N·m | {:+.5} | {:+.5} |",
            t.mean_shift[0], t.mean_shift[1]
        );
        println!(
            "| 5 | {s} shortage energy, active − passive, J (AS energy {:.0} J) | {:+.1} | {:+.1} |",
            t.as_energy_j, t.dshortage_j[0], t.dshortage_j[1]
        );
    }
    for (si, s) in ["Bumpy-ECE", "Random-Constant"].iter().enumerate() {
        let r = f.soc_ripple[si];
        println!(
            "| 6 | {s} HEV SOC ripple (cruise, d(SOC)/dt high-passed ~1 Hz, RMS), 1/s, passive → active | – | {:.3e} → {:.3e} (×{:.1}) |",
            r[0],
            r[1],
            r[1] / r[0]
        );
    }
    println!();
}

// ---------------------------------------------------------------------------------------------------
// The findings

/// Finding 1 (Figs. 10-11): skyhook lowers body bounce and pitch acceleration RMS on Bumpy-ECE, for both
/// vehicles (the ride does not depend on the powertrain, so both see the same).
/// Measured: bounce 0.3715 → 0.2046 m/s² (−44.9 %), pitch 0.4637 → 0.2871 rad/s² (−38.1 %).
#[test]
fn f1_active_suspension_lowers_bounce_and_pitch_on_bumpy_ece() {
    let f = figures();
    for (veh, r) in VEHICLES.iter().zip(&f.ride) {
        assert!(
            r.bounce[1] < 0.7 * r.bounce[0],
            "{veh}: bounce {:?}",
            r.bounce
        );
        assert!(r.pitch[1] < 0.75 * r.pitch[0], "{veh}: pitch {:?}", r.pitch);
    }
    assert_eq!(f.ride[0].bounce, f.ride[1].bounce);
}

/// Finding 2 (Figs. 12-13): AS power rises steeply with speed on Bumpy-ECE.
/// Measured (mean AS supply power on the cycle's constant-speed segments): 2.35 W at 15 km/h, 15.6 W at
/// 32 km/h, 35.1 W at 50 km/h: ×14.9 for ×3.3 in speed (≈ v^2.2).
///
/// DISAGREEMENT with the study: the study finds the AS power "small" on Random-Constant. In ashev the class
/// C road at 80 km/h draws MORE mean power than Bumpy-ECE (measured 40.2 W against 9.34 W over the cycle,
/// and against 35.1 W on the 50 km/h segments); its AS energy per metre is the same (1.81 against 1.79
/// J/m). Only the peak is lower (measured 363 W against 449 W). Asserted as measured.
#[test]
fn f2_as_power_rises_steeply_with_speed_on_bumpy_ece() {
    let f = figures();
    let [p15, p32, p50] = f.as_bumpy_at;
    assert!(
        p15 > 0.0 && p32 > 2.0 * p15 && p50 > 1.5 * p32,
        "{:?}",
        f.as_bumpy_at
    );
    // Steeper than linear in speed: the ratio of speeds is 50/15 = 3.3.
    assert!(p50 > 8.0 * p15, "50 km/h {p50} W against 15 km/h {p15} W");
    // ashev, against the study: Random-Constant draws more mean power than Bumpy-ECE...
    assert!(f.as_mean[1] > 2.5 * f.as_mean[0], "mean {:?}", f.as_mean);
    // ...with about the same energy per metre, and a lower peak.
    assert!(
        (f.as_per_m[1] / f.as_per_m[0] - 1.0).abs() < 0.2,
        "J/m {:?}",
        f.as_per_m
    );
    assert!(f.as_peak[0] > 1.1 * f.as_peak[1], "peak {:?}", f.as_peak);
}

/// Finding 3 (Table 3): AS raises fuel use and emissions for both vehicles.
/// Measured (fuel; HEV SOC-corrected at a common rate, see [`fuel_corrected_pair`]; fuzzy controller):
/// conventional +0.255 % on Bumpy-ECE and +0.352 % on Random-Constant; HEV +0.56 % and +0.68 %. Per km:
/// conventional +0.147 and +0.107 g/km, HEV +0.188 and +0.176 g/km. (The summaries' own SOC-corrected
/// HEV fuel gives +0.53 % and −0.03 %: on Random-Constant the SOC rises by 0.023 and the per-run
/// efficiencies of the correction differ by more than the AS effect.) Tailpipe HC: conventional +0.032 % / +0.47 %, HEV +0.007 % / +0.07 %; CO: conventional
/// +0.23 % / +0.20 %; NOx: conventional −0.006 % / +0.57 %, HEV +0.014 % / +0.09 %.
///
/// DISAGREEMENTS: "more on Bumpy-ECE" holds per km for the conventional car (the city cycle's poor marginal
/// efficiency), not in relative terms (the cold city cycle's base fuel is higher while the AS energy per
/// metre is the same on both roads). The conventional car's NOx on Bumpy-ECE is unchanged (−0.006 %), and
/// the HEV's tailpipe CO is unchanged on both roads: its AS energy comes from the battery over the run and
/// the engine changes by hundredths of a per cent. The HEV's road-to-road comparison depends on the
/// energy manager (the baseline strategy gave +0.62 % vs +0.52 %) and is not asserted.
#[test]
fn f3_as_raises_fuel_and_emissions() {
    let f = figures();
    for (si, s) in SCENARIOS.iter().enumerate() {
        for (vi, veh) in VEHICLES.iter().enumerate() {
            let c = &f.cost[si][vi];
            assert!(
                c.dfuel_rel() > 0.0015,
                "{s}/{veh}: fuel {}",
                pct(c.dfuel_rel())
            );
            // HC rises for both vehicles on both roads.
            assert!(
                c.demis_rel(0) > 0.0,
                "{s}/{veh}: HC {}",
                pct(c.demis_rel(0))
            );
            // The HEV's emissions barely move (no SOC correction of emissions).
            if *veh == "hev" {
                for k in 0..3 {
                    assert!(
                        c.demis_rel(k).abs() < 0.005,
                        "{s}/{veh}: {k} {}",
                        pct(c.demis_rel(k))
                    );
                }
                assert!(
                    c.demis_rel(2) > 0.0,
                    "{s}/{veh}: NOx {}",
                    pct(c.demis_rel(2))
                );
            }
        }
    }
    let conv = |si: usize| &f.cost[si][0];
    // Conventional CO rises on both roads (measured +0.23 %, +0.20 %); NOx on Random-Constant (+0.57 %),
    // HC there by more than on Bumpy-ECE.
    assert!(conv(0).demis_rel(1) > 0.001 && conv(1).demis_rel(1) > 0.001);
    assert!(conv(1).demis_rel(2) > 0.002 && conv(0).demis_rel(2).abs() < 0.001);
    // Conventional: more per km on Bumpy-ECE (measured ×1.38), less in relative terms (measured ×0.73).
    assert!(conv(0).dfuel_g_per_km > 1.15 * conv(1).dfuel_g_per_km);
    assert!(conv(0).dfuel_rel() < 0.9 * conv(1).dfuel_rel());
}

/// Finding 4 (Table 3): cold-started Bumpy-ECE runs emit more tailpipe HC and CO per km than hot-started
/// Random-Constant runs. Measured (smallest ratio over the four variants, fuzzy controller): HC ×6.5, CO
/// ×18 (conventional ×8.3 and ×23).
#[test]
fn f4_cold_bumpy_ece_emits_more_than_hot_random_constant() {
    let [hc, co] = figures().cold_over_hot_min;
    assert!(hc > 4.0, "HC ×{hc}");
    assert!(co > 8.0, "CO ×{co}");
}

/// Finding 5 (Figs. 16-17). Conventional: the AS load reaches the engine demand as high-frequency torque
/// that the lagging engine (τ = 0.2 s) does not deliver, which shows up as shortage. HEV: the AS load is on
/// the bus, and the engine torque only shifts up, smoothly (through the SOC).
/// Measured (RMS above 2 Hz of active − passive, N·m; fuzzy controller): conventional demand 0.108
/// (Bumpy-ECE) and 0.164 (Random-Constant), delivered 0.020 and 0.019; HEV engine demand 0.0007 and
/// 0.0001, delivered 0.0004 and 0.00003. Shortage active − passive: conventional +738 J of 1821 J AS
/// energy, +2828 J of 7832 J; HEV 0.0 and −0.4 J. Mean delivered engine torque shift: conventional +0.035
/// and +0.179 N·m, HEV +0.0012 and +0.035 N·m. "Roughness" (HF RMS / mean shift): conventional 3.1 and
/// 0.91, HEV 0.56 and 0.003.
#[test]
fn f5_conventional_engine_cannot_follow_the_as_torque_hev_engine_shifts_smoothly() {
    let f = figures();
    for (s, t) in SCENARIOS.iter().zip(&f.torque) {
        let [conv_demand, hev_demand] = t.demand_hf;
        let [conv_delivered, hev_delivered] = t.delivered_hf;
        // The conventional engine is asked a high-frequency torque...
        assert!(conv_demand > 0.05, "{s}: {conv_demand}");
        // ...much more than the HEV engine is asked or gives (measured ×150 and more)...
        assert!(
            conv_demand > 50.0 * hev_demand.max(hev_delivered),
            "{s}: {:?} {:?}",
            t.demand_hf,
            t.delivered_hf
        );
        // ...and cannot follow it (measured 0.19 and 0.12 of the demand's content)...
        assert!(
            conv_delivered < 0.35 * conv_demand,
            "{s}: {conv_delivered} of {conv_demand}"
        );
        // ...so the AS adds shortage (measured 41 % and 36 % of the AS energy).
        assert!(
            t.dshortage_j[0] > 0.2 * t.as_energy_j,
            "{s}: {:?}",
            t.dshortage_j
        );
        // The HEV: no AS shortage, and the engine torque shifts up...
        assert!(
            t.dshortage_j[1].abs() < 0.01 * t.as_energy_j,
            "{s}: {:?}",
            t.dshortage_j
        );
        assert!(t.mean_shift[1] > 0.0, "{s}: {:?}", t.mean_shift);
        // ...smoothly: its high-frequency part is small beside the conventional engine's, relative to
        // the shift.
        let roughness = |v: usize| t.delivered_hf[v].max(t.demand_hf[v]) / t.mean_shift[v].abs();
        assert!(
            roughness(1) < 0.5 * roughness(0),
            "{s}: HEV {} conv {}",
            roughness(1),
            roughness(0)
        );
    }
}

/// Finding 6 (Figs. 18-19): the HEV's SOC is smooth without AS and rippled with it.
/// Measured (cruise SOC ripple, see [`soc_ripple`]; fuzzy controller): Bumpy-ECE 5.7e-8 → 2.7e-6 1/s
/// (×47), Random-Constant 5.2e-9 → 2.1e-6 1/s (×409). Over the whole Bumpy-ECE run (launches, gear
/// changes, braking) the passive car's SOC is itself rippled by the motor following the cycle, and the AS
/// adds little to it: the finding holds where the cycle is steady.
#[test]
fn f6_hev_soc_is_rippled_by_the_active_suspension() {
    let [bumpy, random] = figures().soc_ripple;
    assert!(bumpy[1] > 10.0 * bumpy[0], "Bumpy-ECE: {bumpy:?}");
    assert!(random[1] > 50.0 * random[0], "Random-Constant: {random:?}");
    // The ripple is the AS's: about the same size on both roads (measured 2.7e-6 and 2.1e-6 1/s).
    assert!(bumpy[1] > 5e-7 && random[1] > 5e-7, "{bumpy:?} {random:?}");
}
