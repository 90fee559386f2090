//! The road profile as points: read from a CSV file ([`read_profile`]) through the one CSV reader
//! ([`crate::csv_table::CsvTable`]), or written in the scenario (`road: {samples: {...}}`); columns
//! `distance_m` and `height_m`, or `left_m` and `right_m`, each point checked by [`check_distance`]
//! and [`check_height`].

use super::measured::{separator_byte, PastEnd, RoadColumn};
use super::shape::Side;
use super::spec::CsvRoadSpec;
use crate::csv_table::{shown, CsvTable};
use crate::error::{Invalid, Result};
use crate::numerics::table::{Extrapolation, Table1};
use crate::units::LengthUnit;
use std::path::Path;

/// Piecewise-linear CSV profile: one [`Table1`] per track on the shared distance axis (`right` None
/// when one `height_m` column serves both).
#[derive(Debug, Clone)]
pub(crate) struct Table {
    left: Table1,
    right: Option<Table1>,
    /// What the road is past the last point (None: the last height held; the build refuses a road
    /// shorter than the cycle's distance without it).
    past_end: Option<PastEnd>,
}

impl Table {
    /// Height of track `side` at `x_m`, m: 0 before the first point, linear between points; from the
    /// last point on as `past_end` says (the last value held without it).
    #[inline]
    pub(crate) fn height_m(&self, side: Side, x_m: f64) -> f64 {
        let z = match (side, &self.right) {
            (Side::Right, Some(r)) => r,
            _ => &self.left,
        };
        let (x, y) = (z.x(), z.y());
        let (first, last) = (x[0], x[x.len() - 1]);
        if x_m < first {
            return 0.0;
        }
        if x_m >= last {
            return match self.past_end {
                None | Some(PastEnd::Hold) => y[y.len() - 1],
                Some(PastEnd::Flat) => 0.0,
                Some(PastEnd::Repeat) => z.eval(first + (x_m - first) % (last - first)),
            };
        }
        z.eval(x_m)
    }

    /// The distance of the last point, m: where the profile ends.
    pub(crate) fn end_m(&self) -> f64 {
        let x = self.left.x();
        x[x.len() - 1]
    }

    /// Whether one profile serves both tracks.
    pub(crate) fn same_tracks(&self) -> bool {
        self.right.is_none()
    }
}

/// Largest |height| of a CSV road, m: the bound of the built-in bumps' height and sine's amplitude.
pub(crate) const MAX_HEIGHT_M: f64 = 0.5;
/// Largest |distance| of a CSV road, m: 1e7 m, as far as the longest run (`duration_s` <= 1e7 s) could go
/// at 1 m/s; past the last point the road holds its last height.
const MAX_DISTANCE_M: f64 = 1e7;

/// What a road CSV's header must hold, for messages.
const ROAD_COLUMNS: &str = "columns distance_m and either height_m or left_m, right_m";

/// A header's error, with the separator it looks split at if it reads as another separator's.
fn header_error(csv: &CsvTable, message: String) -> crate::error::Error {
    match csv.separator_hint() {
        Some((hint, written)) => csv.error("header", format!("{hint}; set `separator: {written}`")),
        None => csv.error("header", message),
    }
}

/// A column's index in the file, its name there and the unit of its values.
type Col<'a> = (usize, &'a str, LengthUnit);

/// The column the map names for `role` (`distance`, `height`, `left`, `right`), or the error that the
/// file has none by that name, listing the columns it has.
fn find<'a>(csv: &CsvTable, role: &str, c: &'a RoadColumn) -> Result<Col<'a>> {
    match csv.column(&c.name) {
        Some(i) => Ok((i, c.name.as_str(), c.unit)),
        None => Err(header_error(
            csv,
            format!(
                "no column {} (columns.{role}.name); found columns: {}",
                shown(&c.name),
                csv.columns_listed()
            ),
        )),
    }
}

/// Reads a CSV road profile as `spec` says (its columns, units and separator; checked by
/// [`super::RoadSpec::validate`]).
pub(crate) fn read_profile(path: &Path, spec: &CsvRoadSpec) -> Result<Table> {
    let separator = match spec.separator {
        Some(c) => separator_byte(c)
            .map_err(|inv| crate::error::Error::argument("road.csv.separator", c, inv.message))?,
        None => b',',
    };
    let csv = CsvTable::read_with(path, separator)?;
    let (d, tracks): (Col, Vec<Col>) = match &spec.columns {
        None => {
            if let Some(u) = csv
                .header()
                .find(|h| !["distance_m", "height_m", "left_m", "right_m"].contains(h))
            {
                let message = format!("unknown column {}; allowed: {ROAD_COLUMNS}", shown(u));
                return Err(header_error(&csv, message));
            }
            let col = |name: &'static str| csv.column(name).map(|i| (i, name, LengthUnit::M));
            match (
                col("distance_m"),
                col("height_m"),
                col("left_m"),
                col("right_m"),
            ) {
                (Some(d), Some(h), None, None) => (d, vec![h]),
                (Some(d), None, Some(l), Some(r)) => (d, vec![l, r]),
                _ => {
                    let got = format!("needs {ROAD_COLUMNS}, got: {}", csv.columns_listed());
                    return Err(header_error(&csv, got));
                }
            }
        }
        Some(cols) => {
            let tracks = cols.tracks().map_err(|inv| {
                crate::error::Error::argument("road.csv.columns", "", inv.message)
            })?;
            let d = find(&csv, "distance", &cols.distance)?;
            let tracks = tracks
                .into_iter()
                .map(|(role, c)| find(&csv, role, c))
                .collect::<Result<Vec<_>>>()?;
            (d, tracks)
        }
    };
    // Row by row, as the file is read: the first bad cell is reported, the distance first.
    let mut x: Vec<f64> = Vec::with_capacity(csv.len());
    let mut z: Vec<Vec<f64>> = vec![Vec::with_capacity(csv.len()); tracks.len()];
    for row in 0..csv.len() {
        let (dc, dname, dunit) = d;
        let v = dunit.to_m(csv.number(row, dc, dname)?);
        check_distance(x.last().copied(), v).map_err(|m| csv.cell_error(row, dname, m))?;
        x.push(v);
        for (&(c, name, unit), track) in tracks.iter().zip(z.iter_mut()) {
            let h = unit.to_m(csv.number(row, c, name)?);
            check_height(h).map_err(|m| csv.cell_error(row, name, m))?;
            track.push(h);
        }
    }
    if csv.len() < 2 {
        return Err(csv.error(
            "rows",
            format!("needs at least 2 data rows, got {}", csv.len()),
        ));
    }
    table(x, z, spec.past_end).map_err(|e| e.in_file(path.display().to_string()))
}

/// The profile of checked points: distances `x` and one track (both sides) or two (left, right), and
/// what the road is past the last point.
pub(crate) fn table(
    x: Vec<f64>,
    mut z: Vec<Vec<f64>>,
    past_end: Option<PastEnd>,
) -> std::result::Result<Table, Invalid> {
    let right = if z.len() == 2 { z.pop() } else { None };
    let table = |y: Vec<f64>| Table1::new(x.clone(), y, Extrapolation::Clamp);
    Ok(Table {
        left: table(z.pop().unwrap_or_default())?,
        right: right.map(table).transpose()?,
        past_end,
    })
}

/// A point's distance `x`, m, after the point at `prev`: strictly increasing, within [`MAX_DISTANCE_M`].
pub(crate) fn check_distance(prev: Option<f64>, x: f64) -> std::result::Result<(), String> {
    if let Some(prev) = prev {
        if x.is_nan() || x <= prev {
            return Err(format!(
                "distance must be strictly increasing, but {x} follows {prev}"
            ));
        }
    }
    if x.is_nan() || x.abs() > MAX_DISTANCE_M {
        return Err(format!(
            "must be in [-{MAX_DISTANCE_M:e}, {MAX_DISTANCE_M:e}] m, got {x}"
        ));
    }
    Ok(())
}

/// A point's height, m: within ±[`MAX_HEIGHT_M`].
pub(crate) fn check_height(h: f64) -> std::result::Result<(), String> {
    if h.is_nan() || h.abs() > MAX_HEIGHT_M {
        return Err(format!("must be in [-{MAX_HEIGHT_M}, {MAX_HEIGHT_M}] m (as a bump's height or a sine's amplitude), got {h}"));
    }
    Ok(())
}
