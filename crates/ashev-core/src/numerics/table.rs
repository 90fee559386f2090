//! Validated 1-D and 2-D lookup tables with linear / bilinear interpolation.
//!
//! A table cannot be built with a non-monotonic axis, a wrong shape or a non-finite value: both
//! [`Table1::new`]/[`Table2::new`] and deserialisation go through the same checks (deserialisation uses a raw
//! twin and `try_from`). Outside its axes a table is clamped to the edge value or linearly extrapolated from
//! the edge interval, as its [`Extrapolation`] declares.

use crate::error::Invalid;
use serde::{Deserialize, Serialize};

/// What a table returns outside its axis range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Extrapolation {
    /// Hold the edge value.
    #[default]
    Clamp,
    /// Continue the slope of the edge interval.
    Linear,
}

/// Checks an axis: at least two points, finite, strictly increasing.
fn check_axis(field: &str, axis: &[f64]) -> Result<(), Invalid> {
    if axis.len() < 2 {
        return Err(Invalid::new(
            field,
            format!("needs at least 2 points, got {}", axis.len()),
        ));
    }
    for (i, v) in axis.iter().enumerate() {
        if !v.is_finite() {
            return Err(Invalid::new(
                format!("{field}[{i}]"),
                format!("must be finite, got {v}"),
            ));
        }
    }
    for i in 1..axis.len() {
        if axis[i] <= axis[i - 1] {
            return Err(Invalid::new(
                format!("{field}[{i}]"),
                format!(
                    "axis must be strictly increasing, but {} follows {}",
                    axis[i],
                    axis[i - 1]
                ),
            ));
        }
    }
    Ok(())
}

/// Index `i` of the interval `[axis[i], axis[i+1]]` used for `x` (edge intervals outside the range).
#[inline]
pub(crate) fn interval(axis: &[f64], x: f64) -> usize {
    // The number of points <= x (the axis is strictly increasing); the interval starts one below. Map axes
    // are short: a branch-free count over the whole axis (vectorised) beats a binary search's chain of
    // dependent loads there, and gives the same number.
    let n = axis.len();
    let p = if n <= SHORT_AXIS {
        axis.iter().map(|&a| usize::from(a <= x)).sum()
    } else {
        axis.partition_point(|&a| a <= x)
    };
    p.saturating_sub(1).min(n - 2)
}

/// Axes up to this length are searched by counting (see [`interval`]).
const SHORT_AXIS: usize = 32;

/// Where a point lies on a [`Table1`]'s axis: interval and weight, so that tables on the same axis can share
/// one search ([`Table1::locate`], [`Table1::eval_at`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell1 {
    i: usize,
    t: f64,
}

/// Where a point lies on a [`Table2`]'s grid: cell and weights ([`Table2::locate`], [`Table2::eval_at`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell2 {
    i: usize,
    j: usize,
    tx: f64,
    ty: f64,
}

/// Interpolation weight of `x` in interval `i`, clamped to [0, 1] unless extrapolating linearly.
#[inline]
fn weight(axis: &[f64], i: usize, x: f64, mode: Extrapolation) -> f64 {
    let t = (x - axis[i]) / (axis[i + 1] - axis[i]);
    match mode {
        Extrapolation::Clamp => t.clamp(0.0, 1.0),
        Extrapolation::Linear => t,
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTable1 {
    x: Vec<f64>,
    y: Vec<f64>,
    #[serde(default)]
    extrapolation: Extrapolation,
}

/// y(x), piecewise linear.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawTable1")]
pub struct Table1 {
    x: Vec<f64>,
    y: Vec<f64>,
    extrapolation: Extrapolation,
}

impl TryFrom<RawTable1> for Table1 {
    type Error = Invalid;
    fn try_from(r: RawTable1) -> Result<Self, Invalid> {
        Table1::new(r.x, r.y, r.extrapolation)
    }
}

impl Table1 {
    /// A table through the points `(x[i], y[i])`; `x` strictly increasing, all values finite.
    pub fn new(x: Vec<f64>, y: Vec<f64>, extrapolation: Extrapolation) -> Result<Self, Invalid> {
        check_axis("x", &x)?;
        if y.len() != x.len() {
            return Err(Invalid::new(
                "y",
                format!(
                    "must have as many values as x ({}), got {}",
                    x.len(),
                    y.len()
                ),
            ));
        }
        if let Some(i) = y.iter().position(|v| !v.is_finite()) {
            return Err(Invalid::new(
                format!("y[{i}]"),
                format!("must be finite, got {}", y[i]),
            ));
        }
        Ok(Self {
            x,
            y,
            extrapolation,
        })
    }

    /// The axis.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// The values.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// The extrapolation mode.
    pub fn extrapolation(&self) -> Extrapolation {
        self.extrapolation
    }

    /// Interpolated value at `x`.
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        self.eval_at(self.locate(x))
    }

    /// The interval and weight of `x` on this table's axis.
    #[inline]
    pub fn locate(&self, x: f64) -> Cell1 {
        let i = interval(&self.x, x);
        Cell1 {
            i,
            t: weight(&self.x, i, x, self.extrapolation),
        }
    }

    /// The value at a point located on a table with the same axis and extrapolation (see
    /// [`Table1::same_axis`]); `eval_at(locate(x)) == eval(x)` exactly.
    #[inline]
    pub fn eval_at(&self, c: Cell1) -> f64 {
        self.y[c.i] + c.t * (self.y[c.i + 1] - self.y[c.i])
    }

    /// `true` when `other` has the same axis and extrapolation, so a [`Cell1`] of one serves both.
    pub fn same_axis(&self, other: &Table1) -> bool {
        self.x == other.x && self.extrapolation == other.extrapolation
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTable2 {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<Vec<f64>>,
    #[serde(default)]
    extrapolation: Extrapolation,
}

/// z(x, y) on a rectangular grid, bilinear. `z[i][j]` is the value at `(x[i], y[j])`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawTable2", into = "RawTable2Out")]
pub struct Table2 {
    x: Vec<f64>,
    y: Vec<f64>,
    /// Row-major: `z[i * ny + j]`.
    z: Vec<f64>,
    extrapolation: Extrapolation,
}

#[derive(Serialize)]
struct RawTable2Out {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<Vec<f64>>,
    extrapolation: Extrapolation,
}

impl From<Table2> for RawTable2Out {
    fn from(t: Table2) -> Self {
        let ny = t.y.len();
        let z = t.z.chunks(ny).map(|r| r.to_vec()).collect();
        Self {
            x: t.x,
            y: t.y,
            z,
            extrapolation: t.extrapolation,
        }
    }
}

impl TryFrom<RawTable2> for Table2 {
    type Error = Invalid;
    fn try_from(r: RawTable2) -> Result<Self, Invalid> {
        Table2::new(r.x, r.y, r.z, r.extrapolation)
    }
}

impl Table2 {
    /// A table with `z[i][j]` at `(x[i], y[j])`; both axes strictly increasing, `z` of shape
    /// `x.len() × y.len()`, all values finite.
    pub fn new(
        x: Vec<f64>,
        y: Vec<f64>,
        z: Vec<Vec<f64>>,
        extrapolation: Extrapolation,
    ) -> Result<Self, Invalid> {
        check_axis("x", &x)?;
        check_axis("y", &y)?;
        if z.len() != x.len() {
            return Err(Invalid::new(
                "z",
                format!(
                    "must have one row per x value ({}), got {} rows",
                    x.len(),
                    z.len()
                ),
            ));
        }
        let mut flat = Vec::with_capacity(x.len() * y.len());
        for (i, row) in z.iter().enumerate() {
            if row.len() != y.len() {
                return Err(Invalid::new(
                    format!("z[{i}]"),
                    format!(
                        "must have one value per y value ({}), got {}",
                        y.len(),
                        row.len()
                    ),
                ));
            }
            for (j, v) in row.iter().enumerate() {
                if !v.is_finite() {
                    return Err(Invalid::new(
                        format!("z[{i}][{j}]"),
                        format!("must be finite, got {v}"),
                    ));
                }
            }
            flat.extend_from_slice(row);
        }
        Ok(Self {
            x,
            y,
            z: flat,
            extrapolation,
        })
    }

    /// The first axis.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// The second axis.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// The extrapolation mode.
    pub fn extrapolation(&self) -> Extrapolation {
        self.extrapolation
    }

    /// The grid value at `(x[i], y[j])`.
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.z[i * self.y.len() + j]
    }

    /// Bilinear value at `(x, y)`.
    #[inline]
    pub fn eval(&self, x: f64, y: f64) -> f64 {
        self.eval_at(self.locate(x, y))
    }

    /// The cell and weights of `(x, y)` on this table's grid.
    #[inline]
    pub fn locate(&self, x: f64, y: f64) -> Cell2 {
        self.locate_y(self.locate_x(x), y)
    }

    /// Where `x` lies on the first axis: for many lookups at one `x` ([`Table2::locate_y`]).
    #[inline]
    pub fn locate_x(&self, x: f64) -> Cell1 {
        let i = interval(&self.x, x);
        Cell1 {
            i,
            t: weight(&self.x, i, x, self.extrapolation),
        }
    }

    /// As [`Table2::locate_y`], trying the second-axis interval `j_hint` first (a search for a root, say,
    /// asks for many nearby points); the same cell whatever the hint. Returns the cell and its interval.
    #[inline]
    pub fn locate_y_near(&self, cx: Cell1, y: f64, j_hint: usize) -> (Cell2, usize) {
        let a = &self.y;
        // Inside an interval, the interval is the one holding y (the axis is strictly increasing).
        let j = if j_hint + 1 < a.len() && a[j_hint] <= y && y < a[j_hint + 1] {
            j_hint
        } else {
            interval(a, y)
        };
        let c = Cell2 {
            i: cx.i,
            j,
            tx: cx.t,
            ty: weight(a, j, y, self.extrapolation),
        };
        (c, j)
    }

    /// The cell of `(x, y)` with `x` already located by [`Table2::locate_x`]:
    /// `locate_y(locate_x(x), y) == locate(x, y)`.
    #[inline]
    pub fn locate_y(&self, cx: Cell1, y: f64) -> Cell2 {
        let j = interval(&self.y, y);
        Cell2 {
            i: cx.i,
            j,
            tx: cx.t,
            ty: weight(&self.y, j, y, self.extrapolation),
        }
    }

    /// The value at grid column `j` (`y[j]`) with `x` located by [`Table2::locate_x`]: exactly
    /// `eval_at` of the cell `(cx, j)` at weight 0 on the second axis, i.e. `eval(x, y[j])` for `j` below
    /// the last column. Along a fixed `x` the table is linear in `y` between these values.
    #[inline]
    pub fn eval_on_column(&self, cx: Cell1, j: usize) -> f64 {
        let ny = self.y.len();
        let a = self.z[cx.i * ny + j];
        let b = self.z[(cx.i + 1) * ny + j];
        a + cx.t * (b - a)
    }

    /// `true` when `other` has the same axes and extrapolation, so a [`Cell2`] of one serves both.
    pub fn same_grid(&self, other: &Table2) -> bool {
        self.x == other.x && self.y == other.y && self.extrapolation == other.extrapolation
    }

    /// The value at a point located on a table with the same grid (see [`Table2::same_grid`]);
    /// `eval_at(locate(x, y)) == eval(x, y)` exactly.
    #[inline]
    pub fn eval_at(&self, c: Cell2) -> f64 {
        let Cell2 { i, j, tx, ty } = c;
        let ny = self.y.len();
        let z00 = self.z[i * ny + j];
        let z01 = self.z[i * ny + j + 1];
        let z10 = self.z[(i + 1) * ny + j];
        let z11 = self.z[(i + 1) * ny + j + 1];
        let a = z00 + ty * (z01 - z00);
        let b = z10 + ty * (z11 - z10);
        a + tx * (b - a)
    }
}
