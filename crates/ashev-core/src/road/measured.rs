//! What a measured road's spec adds to its points (a CSV file or `samples`): the column map with units
//! and the separator of a CSV ([`RoadColumns`]), and what the road is past its last point ([`PastEnd`]).

use crate::error::Invalid;
use crate::units::LengthUnit;
use serde::{Deserialize, Serialize};

/// What a measured road (CSV or samples) is past its last point. A road shorter than the distance the
/// cycle drives is refused unless one is given; the run's road description then names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum PastEnd {
    /// The profile again from its first point: x → x0 + (x − x0) mod (x_last − x0). A profile whose
    /// last height is not its first has a step at each joint.
    Repeat,
    /// The last height of each track, level.
    Hold,
    /// 0 m (a step where the last height is not 0 m).
    Flat,
}

impl PastEnd {
    /// The option as written (`repeat`).
    pub fn name(self) -> &'static str {
        match self {
            PastEnd::Repeat => "repeat",
            PastEnd::Hold => "hold",
            PastEnd::Flat => "flat",
        }
    }
}

/// One column of a road CSV: its name in the header and the unit its values are written in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RoadColumn {
    /// The column's name in the header, as written there. Required.
    pub name: String,
    /// The unit of its values: `m` (default), `mm`, `cm`, `km`, `ft` or `in`.
    #[serde(default)]
    pub unit: LengthUnit,
}

/// Which columns of a road CSV hold what, for a file whose header is not `distance_m` with `height_m`
/// (or `left_m`, `right_m`) in metres: `distance` and either `height` (both tracks) or `left` and
/// `right`. Other columns of the file are ignored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RoadColumns {
    /// The distance along the road. Required.
    pub distance: RoadColumn,
    /// The height of both tracks (without `left` and `right`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<RoadColumn>,
    /// The height of the left track (with `right`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub left: Option<RoadColumn>,
    /// The height of the right track (with `left`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub right: Option<RoadColumn>,
}

impl RoadColumns {
    /// The height columns by role (`height`, or `left` and `right`); else why not (field relative to
    /// `columns`).
    pub(super) fn tracks(&self) -> Result<Vec<(&'static str, &RoadColumn)>, Invalid> {
        match (&self.height, &self.left, &self.right) {
            (Some(h), None, None) => Ok(vec![("height", h)]),
            (None, Some(l), Some(r)) => Ok(vec![("left", l), ("right", r)]),
            _ => Err(Invalid::new(
                "height",
                "needs height (both tracks), or left and right",
            )),
        }
    }

    /// The map checked: the tracks given, each name non-empty and no name twice.
    pub fn check(&self) -> Result<(), Invalid> {
        let tracks = self.tracks()?;
        let mut names = vec![("distance", &self.distance)];
        names.extend(tracks);
        for (i, (role, c)) in names.iter().enumerate() {
            if c.name.trim().is_empty() {
                return Err(Invalid::new(format!("{role}.name"), "must not be empty"));
            }
            if let Some((other, _)) = names[..i].iter().find(|(_, o)| o.name == c.name) {
                return Err(Invalid::new(
                    format!("{role}.name"),
                    format!("names the same column as {other}.name ('{}')", c.name),
                ));
            }
        }
        Ok(())
    }
}

/// The separator a CSV's fields are split at, checked: one ASCII character that is neither a letter,
/// a digit, a quote, `#`, `.`, `-`, `+`, nor a line break (any of them would split numbers or
/// comments). As the byte the reader takes.
pub(crate) fn separator_byte(c: char) -> Result<u8, Invalid> {
    let bad = !c.is_ascii()
        || c.is_ascii_alphanumeric()
        || matches!(c, '"' | '\'' | '#' | '.' | '-' | '+' | '\n' | '\r');
    if bad {
        return Err(Invalid::new(
            "separator",
            format!(
                "must be one ASCII character that is not a letter, digit, quote, '#', '.', '-', '+' \
                 or line break (e.g. ',', ';', \"\\t\", '|'), got {:?}",
                c
            ),
        ));
    }
    Ok(c as u8)
}
