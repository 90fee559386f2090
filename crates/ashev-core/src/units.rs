//! Unit conversions, each written once. Everything inside the core is SI; these convert what users write
//! (km/h, mph) and what tables show.

/// Kilometres per hour in one metre per second (exact).
pub const KMH_PER_M_PER_S: f64 = 3.6;

/// Kilometres per hour in one mile per hour (exact: 1 mile = 1609.344 m).
pub const KMH_PER_MPH: f64 = 1.609344;

/// Revolutions per minute in one radian per second (60 / 2π).
pub const RPM_PER_RAD_PER_S: f64 = 60.0 / (2.0 * std::f64::consts::PI);

/// Metres in one international foot (exact).
pub const M_PER_FT: f64 = 0.3048;

/// Metres in one inch (exact).
pub const M_PER_IN: f64 = 0.0254;

/// A length unit a CSV column may be written in (`m`, `mm`, `cm`, `km`, `ft`, `in`).
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    schemars::JsonSchema,
)]
pub enum LengthUnit {
    /// Metres (the default).
    #[default]
    #[serde(rename = "m")]
    M,
    /// Millimetres.
    #[serde(rename = "mm")]
    Mm,
    /// Centimetres.
    #[serde(rename = "cm")]
    Cm,
    /// Kilometres.
    #[serde(rename = "km")]
    Km,
    /// International feet (0.3048 m).
    #[serde(rename = "ft")]
    Ft,
    /// Inches (0.0254 m).
    #[serde(rename = "in")]
    In,
}

impl LengthUnit {
    /// `v` in this unit, in metres. Millimetres and centimetres are divided by 1000 and 100 (not
    /// multiplied by 0.001), so an exact decimal in mm gives the same metres as the same decimal in m.
    pub fn to_m(self, v: f64) -> f64 {
        match self {
            LengthUnit::M => v,
            LengthUnit::Mm => v / 1000.0,
            LengthUnit::Cm => v / 100.0,
            LengthUnit::Km => v * 1000.0,
            LengthUnit::Ft => v * M_PER_FT,
            LengthUnit::In => v * M_PER_IN,
        }
    }

    /// The unit as written (`mm`).
    pub fn name(self) -> &'static str {
        match self {
            LengthUnit::M => "m",
            LengthUnit::Mm => "mm",
            LengthUnit::Cm => "cm",
            LengthUnit::Km => "km",
            LengthUnit::Ft => "ft",
            LengthUnit::In => "in",
        }
    }
}
