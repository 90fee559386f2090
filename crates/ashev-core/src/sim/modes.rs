//! A variant's modes: the eigen-analysis of its linearised ride model (the law's linear gain closed
//! around it, as the step check uses it), each labelled by the coordinate that dominates it.
//!
//! Shown by `ashev modes FILE` and `Scenario.modes(variant)` in Python. Laws without a linear gain
//! (passive, semi-active) give the passive car's modes; the actuator's lag is left out (the modes are
//! those of the mechanical state).

use std::path::Path;

use crate::error::Result;
use crate::ride::{Mode, CORNERS, I_WHEEL};
use crate::scenario::Variant;
use crate::vehicle::MassMode;

/// The modes of `variant`'s ride model (built here, and checked against the step as a run's is),
/// lowest natural frequency first; `None` without a road (no ride model), empty if the eigenvalue
/// iteration did not converge. A model that cannot be built is the variant's located error. With a
/// test mass built from the parts (docs/MODEL.md §2.5) the whole variant is built (its maps resolved
/// against `base_dir`), so the modes are those of the car at that mass.
pub fn modes(variant: &Variant, base_dir: &Path) -> Result<Option<Vec<Mode>>> {
    let locate = |r| variant.origin.locate(r);
    let model =
        if variant.vehicle.mass_mode() == MassMode::BuiltUp && variant.spec.powertrain.is_some() {
            super::build::build(variant, base_dir, None)
                .map_err(locate)?
                .ride
                .map(|(m, _, _)| m)
        } else {
            super::build::ride_model(variant, &variant.vehicle).map_err(locate)?
        };
    Ok(model.map(|m| m.modes()))
}

/// The mode's shape label: `bounce`, `pitch`, `roll`, or for a wheel-hop mode its axle and whether the
/// axle's two wheels move in phase or in anti-phase (`wheel hop front, in phase`); a wheel that moves
/// nearly alone (its partner below [`PARTNER_SHARE`] of it) is named by its corner (`wheel hop fl`).
pub fn label(mode: &Mode) -> String {
    let Some(corner) = I_WHEEL.iter().position(|&i| i == mode.dominant_dof) else {
        return mode.kind.to_string();
    };
    // fl <-> fr, rl <-> rr: the other wheel of the same axle (the dominant entry is +1).
    let partner = mode.shape[I_WHEEL[corner ^ 1]];
    let axle = if corner < 2 { "front" } else { "rear" };
    if partner.abs() < PARTNER_SHARE {
        format!("{} {}", mode.kind, CORNERS[corner])
    } else if partner > 0.0 {
        format!("{} {axle}, in phase", mode.kind)
    } else {
        format!("{} {axle}, anti-phase", mode.kind)
    }
}

/// Below this share of the dominant wheel's amplitude, the axle's other wheel counts as still.
pub const PARTNER_SHARE: f64 = 0.3;

/// The body coordinates (`bounce`, `pitch`, `roll`) no mode of `found` is dominated by: their
/// eigenvalues are real (over-damped, as strong skyhook gains make them), so no oscillating mode shows.
pub fn not_oscillating(found: &[Mode]) -> Vec<&'static str> {
    ["bounce", "pitch", "roll"]
        .into_iter()
        .filter(|k| !found.iter().any(|m| m.kind == *k))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::load_any;

    /// The labels and frequency ranges of the study's car (docs/MODEL.md §2, §3.5) without an actuator: a body mode
    /// per body coordinate near 1-2 Hz, and per axle an in-phase and an anti-phase wheel hop near
    /// 10-12 Hz (left and right are alike).
    #[test]
    fn the_passive_car_has_three_body_modes_and_two_wheel_hops_per_axle() {
        let s = load_any("builtin:ride_bump").unwrap();
        let passive = &s.variants[0];
        let m = modes(passive, Path::new(".")).unwrap().unwrap();
        let mut labels: Vec<String> = m.iter().map(label).collect();
        labels.sort();
        assert_eq!(
            labels,
            [
                "bounce",
                "pitch",
                "roll",
                "wheel hop front, anti-phase",
                "wheel hop front, in phase",
                "wheel hop rear, anti-phase",
                "wheel hop rear, in phase"
            ]
        );
        assert!(not_oscillating(&m).is_empty());
        for mode in &m {
            // λ = -ζ ω_n ± i ω_n √(1 - ζ²): the three figures must agree with each other.
            let wd = mode.natural_hz * (1.0 - mode.damping_ratio.powi(2)).sqrt();
            assert!(
                (wd - mode.damped_hz).abs() < 1e-9 * mode.natural_hz,
                "{mode:?}"
            );
            let band = if mode.kind == "wheel hop" {
                5.0..25.0
            } else {
                0.5..3.0
            };
            assert!(band.contains(&mode.natural_hz), "{mode:?}");
        }
        // The wheel hop against a hand estimate: a wheel on its tyre and spring, sqrt((k_t + k_s) / m_u)
        // / 2π, within 15 % (the body is not infinitely heavy, the damper shifts |λ| a little).
        let r = &passive.vehicle.ride;
        let hand = ((r.tyre_stiffness_front_n_per_m + r.spring_stiffness_front_n_per_m)
            / r.unsprung_mass_front_kg)
            .sqrt()
            / (2.0 * std::f64::consts::PI);
        let front: Vec<&Mode> = m
            .iter()
            .filter(|x| label(x).starts_with("wheel hop front"))
            .collect();
        for f in front {
            assert!(
                (f.natural_hz / hand - 1.0).abs() < 0.15,
                "{f:?} against {hand} Hz"
            );
        }
    }

    #[test]
    fn the_skyhook_car_over_damps_some_body_modes() {
        let s = load_any("builtin:ride_bump").unwrap();
        let m = modes(&s.variants[1], Path::new(".")).unwrap().unwrap();
        let missing = not_oscillating(&m);
        let shown = m.iter().filter(|x| x.kind != "wheel hop").count();
        assert_eq!(missing.len() + shown, 3, "{m:?}");
    }

    #[test]
    fn a_powertrain_only_scenario_has_no_modes() {
        let s = load_any("builtin:pt_udds_hot").unwrap();
        assert!(s
            .variants
            .iter()
            .all(|v| modes(v, Path::new(".")).unwrap().is_none()));
    }
}
