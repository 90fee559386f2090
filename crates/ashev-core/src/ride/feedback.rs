//! State feedback from the file (`suspension.control.state_feedback`): a gain matrix over named states
//! giving the four actuator forces, and the named states themselves (what a sampled law written
//! outside the core, e.g. in Python, is handed).
//!
//! The named states ([`STATE_NAMES`]; conventions of [`crate::ride`], z up, corner order fl, fr, rl, rr):
//! - `body_bounce_m`, `body_pitch_rad`, `body_roll_rad`: `z`, `θ` (nose down), `φ` (left up), absolute;
//! - `body_bounce_vel_m_per_s`, `body_pitch_vel_rad_per_s`, `body_roll_vel_rad_per_s`: their rates;
//! - `suspension_deflection_<c>_m`: `z_b,c - z_w,c` (extension positive), m;
//! - `suspension_deflection_rate_<c>_m_per_s`: `ż_b,c - ż_w,c`, m/s;
//! - `tyre_deflection_<c>_m`: `z_r,c - z_w,c` (compression positive, road-relative), m;
//! - `wheel_vel_<c>_m_per_s`: `ż_w,c`, absolute, m/s;
//! - `body_vel_<c>_m_per_s`: the body corner's velocity `ż_b,c = ż - x_c θ̇ + y_c φ̇`, absolute, m/s
//!   (what skyhook reads).
//!
//! The force at corner `i` is `F_i = Σ_j G_ij s_j` (N, up on the body), `s_j` the state named by
//! `states[j]`; each named state is linear in the mechanical state and the road heights, so the law is
//! `F = G_x x + G_r z_r` ([`FeedbackGain`]); the linear tools see `G_x` (the road as a disturbance).

use super::layout::{Corners, CORNERS, I_BOUNCE, I_PITCH, I_ROLL, I_WHEEL, N_DOF, N_MECH};
use crate::check;
use crate::error::Invalid;
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// Number of named states.
pub const N_NAMED: usize = 6 + 5 * 4;

/// The names of the states a gain (or a sampled external law) reads, in the order of
/// `named_states` (the values a law is handed each control period).
pub const STATE_NAMES: [&str; N_NAMED] = [
    "body_bounce_m",
    "body_pitch_rad",
    "body_roll_rad",
    "body_bounce_vel_m_per_s",
    "body_pitch_vel_rad_per_s",
    "body_roll_vel_rad_per_s",
    "suspension_deflection_fl_m",
    "suspension_deflection_fr_m",
    "suspension_deflection_rl_m",
    "suspension_deflection_rr_m",
    "suspension_deflection_rate_fl_m_per_s",
    "suspension_deflection_rate_fr_m_per_s",
    "suspension_deflection_rate_rl_m_per_s",
    "suspension_deflection_rate_rr_m_per_s",
    "tyre_deflection_fl_m",
    "tyre_deflection_fr_m",
    "tyre_deflection_rl_m",
    "tyre_deflection_rr_m",
    "wheel_vel_fl_m_per_s",
    "wheel_vel_fr_m_per_s",
    "wheel_vel_rl_m_per_s",
    "wheel_vel_rr_m_per_s",
    "body_vel_fl_m_per_s",
    "body_vel_fr_m_per_s",
    "body_vel_rl_m_per_s",
    "body_vel_rr_m_per_s",
];

/// Largest magnitude of a gain entry, N per state unit.
const GAIN_ENTRY_MAX: f64 = 1e9;

/// `state_feedback: {states, gain}`: `F_i = Σ_j gain[i][j] · (state named states[j])`, N.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StateFeedbackSpec {
    /// The states the gain reads, each once, from [`STATE_NAMES`].
    pub states: Vec<String>,
    /// Four rows (corners fl, fr, rl, rr), one entry per state, N per the state's unit (N/m, N s/m,
    /// N/rad, N s/rad), each in [-1e9, 1e9].
    pub gain: Vec<Vec<f64>>,
}

impl StateFeedbackSpec {
    /// Shape and name checks; `Invalid.field` relative to the `state_feedback` mapping.
    pub(super) fn validate(&self) -> Result<(), Invalid> {
        if self.states.is_empty() {
            return Err(Invalid::new("states", "needs at least one state name"));
        }
        for (j, s) in self.states.iter().enumerate() {
            if !STATE_NAMES.contains(&s.as_str()) {
                return Err(Invalid::new(
                    format!("states[{j}]"),
                    format!("unknown state `{s}`; allowed: {}", STATE_NAMES.join(", ")),
                ));
            }
            if self.states[..j].contains(s) {
                return Err(Invalid::new(
                    format!("states[{j}]"),
                    format!("`{s}` is given twice; give each state once"),
                ));
            }
        }
        if self.gain.len() != 4 {
            return Err(Invalid::new(
                "gain",
                format!(
                    "must have 4 rows (corners {}), got {}",
                    CORNERS.join(", "),
                    self.gain.len()
                ),
            ));
        }
        let n = self.states.len();
        for (i, row) in self.gain.iter().enumerate() {
            if row.len() != n {
                return Err(Invalid::new(
                    format!("gain[{i}]"),
                    format!(
                        "must have one entry per state ({n}, as `states`), got {}",
                        row.len()
                    ),
                ));
            }
            for (j, &g) in row.iter().enumerate() {
                check::in_range(
                    &format!("gain[{i}][{j}]"),
                    g,
                    -GAIN_ENTRY_MAX,
                    GAIN_ENTRY_MAX,
                    "N per state unit",
                )?;
            }
        }
        Ok(())
    }
}

/// One named state as `c · x + d · z_r` over the mechanical state `x` and the road heights `z_r`.
type StateRow = (SVector<f64, N_MECH>, Corners);

/// The rows of every named state for corner positions `x_c` (forward of the CG, m) and `y_c` (left of
/// it, m), in [`STATE_NAMES`]' order.
fn state_rows(x_c: &Corners, y_c: &Corners) -> [StateRow; N_NAMED] {
    let mut rows = [(SVector::<f64, N_MECH>::zeros(), Corners::zeros()); N_NAMED];
    for (r, q) in [I_BOUNCE, I_PITCH, I_ROLL].into_iter().enumerate() {
        rows[r].0[q] = 1.0;
        rows[3 + r].0[N_DOF + q] = 1.0;
    }
    for c in 0..4 {
        // z_b,c - z_w,c and its rate, and ż_b,c.
        for (r, off) in [(6 + c, 0), (10 + c, N_DOF), (22 + c, N_DOF)] {
            rows[r].0[off + I_BOUNCE] = 1.0;
            rows[r].0[off + I_PITCH] = -x_c[c];
            rows[r].0[off + I_ROLL] = y_c[c];
        }
        rows[6 + c].0[I_WHEEL[c]] = -1.0;
        rows[10 + c].0[N_DOF + I_WHEEL[c]] = -1.0;
        rows[14 + c].0[I_WHEEL[c]] = -1.0;
        rows[14 + c].1[c] = 1.0;
        rows[18 + c].0[N_DOF + I_WHEEL[c]] = 1.0;
    }
    rows
}

/// The named states of mechanical state `x` (its first [`N_MECH`] entries) on road heights `z_road_m`
/// (corner order), in [`STATE_NAMES`]' order, for corner positions `x_c`, `y_c` (m).
pub(crate) fn named_states(
    x_c: &Corners,
    y_c: &Corners,
    x: &[f64],
    z_road_m: &[f64; 4],
) -> [f64; N_NAMED] {
    let xm = SVector::<f64, N_MECH>::from_column_slice(&x[..N_MECH]);
    let zr = Corners::from(*z_road_m);
    let rows = state_rows(x_c, y_c);
    std::array::from_fn(|j| rows[j].0.dot(&xm) + rows[j].1.dot(&zr))
}

/// A state feedback resolved over the mechanical state and the road: `F = G_x x + G_r z_r`, N.
#[derive(Debug, Clone)]
pub(crate) struct FeedbackGain {
    /// `G_x`'s rows as column vectors (one per corner), N per state unit.
    pub rows: [SVector<f64, N_MECH>; 4],
    /// `G_r`, N/m (non-zero only where the gain reads a tyre deflection).
    pub road: SMatrix<f64, 4, 4>,
    /// `G_r` is not zero.
    pub reads_road: bool,
}

impl FeedbackGain {
    /// The gain of `spec` (checked) for corner positions `x_c`, `y_c` (m).
    pub fn new(spec: &StateFeedbackSpec, x_c: &Corners, y_c: &Corners) -> Self {
        let all = state_rows(x_c, y_c);
        let mut gx = SMatrix::<f64, 4, N_MECH>::zeros();
        let mut road = SMatrix::<f64, 4, 4>::zeros();
        for (j, name) in spec.states.iter().enumerate() {
            let Some(r) = STATE_NAMES.iter().position(|n| n == name) else {
                continue; // refused by `validate`
            };
            for i in 0..4 {
                let g = spec.gain[i][j];
                for (k, &c) in all[r].0.iter().enumerate() {
                    gx[(i, k)] += g * c;
                }
                for (k, &c) in all[r].1.iter().enumerate() {
                    road[(i, k)] += g * c;
                }
            }
        }
        Self {
            rows: std::array::from_fn(|c| gx.row(c).transpose()),
            reads_road: road.iter().any(|&v| v != 0.0),
            road,
        }
    }

    /// `G_x`, 4 × 14, N per state unit.
    pub fn state_gain(&self) -> SMatrix<f64, 4, N_MECH> {
        SMatrix::<f64, 4, N_MECH>::from_fn(|r, c| self.rows[r][c])
    }
}
