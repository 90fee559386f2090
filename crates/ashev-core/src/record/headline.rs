//! The headline metrics of a run, written once: the study's Table 3 (fuel, emissions, the active
//! suspension's energy and power, comfort) and what says whether a run can be trusted (tyre lift-off,
//! power shortage, the SOC at both ends). Each is a dotted path into `summary.json` with a short label
//! and the unit it is shown in. The command line's table and the report's Table 3 show them, and
//! `sweep.csv` holds them when a sweep names no `metrics:`.

/// One headline metric.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Headline {
    /// Dotted path into `summary.json`, e.g. `powertrain.fuel_l_per_100km`.
    pub path: &'static str,
    /// Short label for tables, e.g. `fuel corr.`.
    pub label: &'static str,
    /// The unit it is shown in, e.g. `kJ`.
    pub unit: &'static str,
    /// Factor from the summary's SI value to the shown unit (0.001 for J to kJ).
    pub scale: f64,
}

const fn h(path: &'static str, label: &'static str, unit: &'static str, scale: f64) -> Headline {
    Headline {
        path,
        label,
        unit,
        scale,
    }
}

/// The headline metrics, in table order.
pub const HEADLINE_METRICS: [Headline; 18] = [
    h("powertrain.fuel_l_per_100km", "fuel", "L/100km", 1.0),
    h(
        "powertrain.fuel_l_per_100km_soc_corrected",
        "fuel corr.",
        "L/100km",
        1.0,
    ),
    h("powertrain.hc_g_per_km", "HC", "g/km", 1.0),
    h("powertrain.co_g_per_km", "CO", "g/km", 1.0),
    h("powertrain.nox_g_per_km", "NOx", "g/km", 1.0),
    h("active_suspension.energy_j", "AS energy", "kJ", 1e-3),
    h("active_suspension.mean_power_w", "AS mean power", "W", 1.0),
    h(
        "active_suspension.mean_positive_power_w",
        "AS mean pos. power",
        "W",
        1.0,
    ),
    h("active_suspension.peak_power_w", "AS peak power", "W", 1.0),
    h(
        "ride.bounce_acc_rms_m_per_s2",
        "bounce acc RMS",
        "m/s²",
        1.0,
    ),
    h(
        "ride.pitch_acc_rms_rad_per_s2",
        "pitch acc RMS",
        "rad/s²",
        1.0,
    ),
    h(
        "ride.roll_acc_rms_rad_per_s2",
        "roll acc RMS",
        "rad/s²",
        1.0,
    ),
    h(
        "ride.iso2631_wk_rms_m_per_s2",
        "ISO 2631 Wk RMS",
        "m/s²",
        1.0,
    ),
    h("ride.suspension_travel_max_m", "travel max", "mm", 1e3),
    h("ride.tyre_contact_loss_s", "tyre lift-off", "s", 1.0),
    h("powertrain.shortage_energy_j", "power shortage", "kJ", 1e-3),
    h("powertrain.soc_start", "SOC start", "-", 1.0),
    h("powertrain.soc_end", "SOC end", "-", 1.0),
];

#[cfg(test)]
mod tests {
    use super::*;

    /// Every path names a number of a real summary.json (the golden one of bumpy_ece's `hev_active`,
    /// which has every section), so a renamed field cannot leave a metric that is never found.
    #[test]
    fn every_headline_path_is_a_number_of_a_summary() {
        let text = include_str!("../../../../tests/golden/bumpy_ece/hev_active.json");
        let doc: serde_json::Value = serde_json::from_str(text).unwrap();
        for m in HEADLINE_METRICS {
            let (section, field) = m.path.split_once('.').unwrap();
            assert!(doc[section][field].is_f64(), "{}", m.path);
            assert!(m.scale > 0.0 && !m.label.is_empty() && !m.unit.is_empty());
        }
    }
}
