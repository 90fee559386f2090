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
    /// What the number is, in one line (the report's glossary under Table 3 and its tooltips, the
    /// guide's list of Table 3's rows).
    pub meaning: &'static str,
    /// Whether a smaller value is the better one (a sweep's table names the best run); false for a
    /// metric that is not a cost (the SOC at either end, the actuators' net mean power).
    pub lower_is_better: bool,
}

/// A metric where less is better.
const fn h(
    path: &'static str,
    label: &'static str,
    unit: &'static str,
    scale: f64,
    meaning: &'static str,
) -> Headline {
    Headline {
        path,
        label,
        unit,
        scale,
        meaning,
        lower_is_better: true,
    }
}

/// A metric that is not ranked: neither better nor worse when smaller (a state, or a net power whose
/// sign says which way energy flows).
const fn unranked(
    path: &'static str,
    label: &'static str,
    unit: &'static str,
    meaning: &'static str,
) -> Headline {
    Headline {
        path,
        label,
        unit,
        scale: 1.0,
        meaning,
        lower_is_better: false,
    }
}

/// The headline metrics, in table order.
pub const HEADLINE_METRICS: [Headline; 18] = [
    h(
        "powertrain.fuel_l_per_100km",
        "fuel",
        "L/100km",
        1.0,
        "fuel the engine burned over the cycle, per 100 km driven",
    ),
    h(
        "powertrain.fuel_l_per_100km_soc_corrected",
        "fuel corr.",
        "L/100km",
        1.0,
        "fuel with the battery's SOC change charged (or credited) as the fuel that would restore it; \
         equal to fuel for the conventional car",
    ),
    h(
        "powertrain.hc_g_per_km",
        "HC",
        "g/km",
        1.0,
        "unburnt hydrocarbons out of the tailpipe (after the catalyst), per km",
    ),
    h(
        "powertrain.co_g_per_km",
        "CO",
        "g/km",
        1.0,
        "carbon monoxide out of the tailpipe (after the catalyst), per km",
    ),
    h(
        "powertrain.nox_g_per_km",
        "NOx",
        "g/km",
        1.0,
        "nitrogen oxides out of the tailpipe (after the catalyst), per km",
    ),
    h(
        "active_suspension.energy_j",
        "AS energy",
        "kJ",
        1e-3,
        "energy the active suspension's actuators drew from their supply (positive power only, over \
         the supply's efficiency); 0 for the semi-active damper, whose valve power is not modelled",
    ),
    unranked(
        "active_suspension.mean_power_w",
        "AS mean power",
        "W",
        "mean net mechanical power of the actuators (force times suspension velocity), negative when \
         they absorb more than they put in",
    ),
    h(
        "active_suspension.mean_positive_power_w",
        "AS mean pos. power",
        "W",
        1.0,
        "mean of the actuators' positive mechanical power only (the work they put in, per second)",
    ),
    h(
        "active_suspension.peak_power_w",
        "AS peak power",
        "W",
        1.0,
        "largest power the actuators drew from their supply at any instant",
    ),
    h(
        "ride.bounce_acc_rms_m_per_s2",
        "bounce acc RMS",
        "m/s²",
        1.0,
        "root mean square of the body's vertical acceleration at its centre of gravity",
    ),
    h(
        "ride.pitch_acc_rms_rad_per_s2",
        "pitch acc RMS",
        "rad/s²",
        1.0,
        "root mean square of the body's pitch angular acceleration",
    ),
    h(
        "ride.roll_acc_rms_rad_per_s2",
        "roll acc RMS",
        "rad/s²",
        1.0,
        "root mean square of the body's roll angular acceleration",
    ),
    h(
        "ride.iso2631_wk_rms_m_per_s2",
        "ISO 2631 Wk RMS",
        "m/s²",
        1.0,
        "root mean square of the vertical acceleration weighted by ISO 2631-1's Wk filter (comfort as a \
         seated person feels it)",
    ),
    h(
        "ride.suspension_travel_max_m",
        "travel max",
        "mm",
        1e3,
        "largest suspension deflection of any corner from its static position",
    ),
    h(
        "ride.tyre_contact_loss_s",
        "tyre lift-off",
        "s",
        1.0,
        "time with at least one tyre off the road (its normal force zero)",
    ),
    h(
        "powertrain.shortage_energy_j",
        "power shortage",
        "kJ",
        1e-3,
        "energy the cycle asked for that the power sources did not deliver in time (the engine's lag \
         and torque limit, the motor's and battery's limits)",
    ),
    unranked(
        "powertrain.soc_start",
        "SOC start",
        "-",
        "battery state of charge at the start of the run (HEV)",
    ),
    unranked(
        "powertrain.soc_end",
        "SOC end",
        "-",
        "battery state of charge at the end of the run (HEV)",
    ),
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
            assert!(
                !m.meaning.is_empty() && !m.meaning.contains('\n'),
                "{}",
                m.path
            );
        }
    }

    /// The guide's list of Table 3's rows says of every metric what the report's glossary says.
    #[test]
    fn the_guide_explains_every_row_as_the_report_does() {
        let guide = include_str!("../../../../docs/GUIDE.md");
        for m in HEADLINE_METRICS {
            let line = format!(
                "- **{}** ({}), `{}`: {}.",
                m.label, m.unit, m.path, m.meaning
            );
            assert!(
                guide.lines().any(|l| l == line),
                "docs/GUIDE.md lacks: {line}"
            );
        }
    }
}
