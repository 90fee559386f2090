//! The road profile as points: read from a CSV file ([`read_profile`]) through the one CSV reader
//! ([`crate::csv_table::CsvTable`]), or written in the scenario (`road: {samples: {...}}`); columns
//! `distance_m` and `height_m`, or `left_m` and `right_m`, each point checked by [`check_distance`]
//! and [`check_height`].

use super::shape::Side;
use crate::csv_table::{shown, CsvTable};
use crate::error::{Invalid, Result};
use crate::numerics::table::{Extrapolation, Table1};
use std::path::Path;

/// Piecewise-linear CSV profile: one [`Table1`] per track on the shared distance axis (`right` None
/// when one `height_m` column serves both).
#[derive(Debug, Clone)]
pub(crate) struct Table {
    left: Table1,
    right: Option<Table1>,
}

impl Table {
    /// Height of track `side` at `x_m`, m: 0 before the first point, linear between points, the last
    /// value from the last point on.
    #[inline]
    pub(crate) fn height_m(&self, side: Side, x_m: f64) -> f64 {
        let z = match (side, &self.right) {
            (Side::Right, Some(r)) => r,
            _ => &self.left,
        };
        let (x, y) = (z.x(), z.y());
        if x_m < x[0] {
            return 0.0;
        }
        if x_m >= x[x.len() - 1] {
            return y[y.len() - 1];
        }
        z.eval(x_m)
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

/// Reads a CSV road profile.
pub(crate) fn read_profile(path: &Path) -> Result<Table> {
    let csv = CsvTable::read(path)?;
    if let Some(u) = csv
        .header()
        .find(|h| !["distance_m", "height_m", "left_m", "right_m"].contains(h))
    {
        return Err(csv.error(
            "header",
            format!("unknown column {}; allowed: {ROAD_COLUMNS}", shown(u)),
        ));
    }
    let col = |name: &str| csv.column(name);
    let (d, tracks) = match (
        col("distance_m"),
        col("height_m"),
        col("left_m"),
        col("right_m"),
    ) {
        (Some(d), Some(h), None, None) => (d, vec![(h, "height_m")]),
        (Some(d), None, Some(l), Some(r)) => (d, vec![(l, "left_m"), (r, "right_m")]),
        _ => {
            return Err(csv.error(
                "header",
                format!("needs {ROAD_COLUMNS}, got: {}", csv.columns_listed()),
            ))
        }
    };
    // Row by row, as the file is read: the first bad cell is reported, the distance first.
    let mut x: Vec<f64> = Vec::with_capacity(csv.len());
    let mut z: Vec<Vec<f64>> = vec![Vec::with_capacity(csv.len()); tracks.len()];
    for row in 0..csv.len() {
        let v = csv.number(row, d, "distance_m")?;
        check_distance(x.last().copied(), v).map_err(|m| csv.cell_error(row, "distance_m", m))?;
        x.push(v);
        for (&(c, name), track) in tracks.iter().zip(z.iter_mut()) {
            let h = csv.number(row, c, name)?;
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
    table(x, z).map_err(|e| e.in_file(path.display().to_string()))
}

/// The profile of checked points: distances `x` and one track (both sides) or two (left, right).
pub(crate) fn table(x: Vec<f64>, mut z: Vec<Vec<f64>>) -> std::result::Result<Table, Invalid> {
    let right = if z.len() == 2 { z.pop() } else { None };
    let table = |y: Vec<f64>| Table1::new(x.clone(), y, Extrapolation::Clamp);
    Ok(Table {
        left: table(z.pop().unwrap_or_default())?,
        right: right.map(table).transpose()?,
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
