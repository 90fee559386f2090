//! Axis labels of sweep figures, from one table: a headline metric's own label, unit and scale
//! ([`HEADLINE_METRICS`]); any other dotted key is named by its last segment with the unit its suffix
//! spells (`c_sky_n_s_per_m` is "c sky (N s/m)", the project's naming rule for fields and channels).

use crate::record::headline::HEADLINE_METRICS;

/// Unit suffixes of field names and how a label writes them, longest first.
const UNITS: [(&str, &str); 22] = [
    ("_n_s_per_m", "N s/m"),
    ("_rad_per_s2", "rad/s²"),
    ("_m_per_s2", "m/s²"),
    ("_rad_per_s", "rad/s"),
    ("_l_per_100km", "L/100km"),
    ("_g_per_km", "g/km"),
    ("_n_per_m", "N/m"),
    ("_m_per_s", "m/s"),
    ("_kmh", "km/h"),
    ("_n_m", "N m"),
    ("_kw", "kW"),
    ("_kg", "kg"),
    ("_hz", "Hz"),
    ("_pct", "%"),
    ("_mm", "mm"),
    ("_rad", "rad"),
    ("_m", "m"),
    ("_j", "J"),
    ("_w", "W"),
    ("_s", "s"),
    ("_n", "N"),
    ("_g", "g"),
];

/// Keys whose values are names, and what they are.
const CATEGORIES: [(&str, &str); 1] = [("road.iso8608.class", "ISO 8608 road class")];

/// A quantity's label with its unit and the factor from its SI value to that unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Label {
    /// `name (unit)`.
    pub text: String,
    /// Factor from the stored value to the unit shown.
    pub scale: f64,
}

/// The label of a summary path or swept key.
pub fn label(path: &str) -> Label {
    if let Some(m) = HEADLINE_METRICS.iter().find(|m| m.path == path) {
        return Label {
            text: format!("{} ({})", m.label, m.unit),
            scale: m.scale,
        };
    }
    if let Some((_, name)) = CATEGORIES.iter().find(|(k, _)| *k == path) {
        return Label {
            text: format!("{name} (A-H)"),
            scale: 1.0,
        };
    }
    let last = path.rsplit('.').next().unwrap_or(path);
    let (stem, unit) = UNITS
        .iter()
        .find_map(|(suffix, unit)| Some((last.strip_suffix(suffix)?, *unit)))
        .unwrap_or((last, "-"));
    let parent = path
        .rsplit('.')
        .nth(1)
        .filter(|p| ["constant", "iso8608", "bumps", "sine"].contains(p));
    let name = match parent {
        Some(p) => format!("{} {}", p, stem.replace('_', " ")),
        None => stem.replace('_', " "),
    };
    Label {
        text: format!("{name} ({unit})"),
        scale: 1.0,
    }
}
