//! Loading and checking: the file form (raw twins) and the validation of variables, sets and coverage
//! and of the rule table.

use std::fmt;

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};

use super::set::{Aggregation, FuzzySet, Shape, Variable, INPUTS, MAX_SETS};
use crate::error::Invalid;
use crate::map_file::MapHeader;

// ------------------------------------------------------------------------------------------------
// File form (raw twins)

/// A fuzzy set as written, not yet checked (raw twin of [`FuzzySet`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFuzzySet {
    /// Label of the set (documentation only).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub name: String,
    /// Membership function shape.
    pub shape: Shape,
    /// The shape's defining points, in the variable's units, non-decreasing (see [`Shape`]).
    pub points: Vec<f64>,
}

/// An input or output variable as written, not yet checked (raw twin of [`Variable`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawVariable {
    /// Variable name.
    pub name: String,
    /// What the variable means and how it is scaled (documentation only).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// `[min, max]` of the variable's universe of discourse.
    pub universe: [f64; 2],
    /// The variable's fuzzy sets, referred to by 1-based index in the rules.
    pub sets: Vec<RawFuzzySet>,
}

/// A rule table as written: nested lists (a row per set of input 0, in it an entry per set of input 1)
/// of 1-based output-set indices, 0 meaning "no rule".
///
/// Deserialises from an integer (a cell) or a list of tables; a fractional number is refused with the
/// path of the cell. Shape (two levels, one per input) and index range are checked by
/// [`FuzzySystem::new`](super::FuzzySystem::new).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(untagged)]
pub enum RuleTable {
    /// One cell: the output set index (1-based, 0 = no rule).
    Cell(i64),
    /// One level of the table: entry `k` is for set `k + 1` of this level's input.
    Table(Vec<RuleTable>),
}

impl<'de> Deserialize<'de> for RuleTable {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        d.deserialize_any(RuleTableVisitor)
    }
}

struct RuleTableVisitor;

impl<'de> Visitor<'de> for RuleTableVisitor {
    type Value = RuleTable;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an output set index (integer, 0 = no rule) or a list of them")
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> std::result::Result<RuleTable, E> {
        Ok(RuleTable::Cell(v))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> std::result::Result<RuleTable, E> {
        Ok(RuleTable::Cell(i64::try_from(v).unwrap_or(i64::MAX)))
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> std::result::Result<RuleTable, E> {
        if v.fract() == 0.0 && v.abs() < 1e15 {
            Ok(RuleTable::Cell(v as i64))
        } else {
            Err(E::custom(format!(
                "an output set index must be a whole number, got {v}"
            )))
        }
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<RuleTable, A::Error> {
        let mut v = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(MAX_SETS));
        while let Some(e) = seq.next_element()? {
            v.push(e);
        }
        Ok(RuleTable::Table(v))
    }
}

/// A fuzzy-system file as written, not yet checked (raw twin of [`FuzzySystem`](super::FuzzySystem)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFuzzySystem {
    /// The header every map file shares (version, name, description, provenance).
    #[serde(flatten)]
    pub header: MapHeader,
    /// Aggregation of the clipped output sets (default max).
    #[serde(default)]
    pub aggregation: Aggregation,
    /// The two input variables, in the order [`FuzzySystem::eval2`](super::FuzzySystem::eval2) takes
    /// their values.
    pub inputs: Vec<RawVariable>,
    /// The output variable.
    pub output: RawVariable,
    /// The rule table: `rules[i][j]` for input 0 in set i + 1 and input 1 in set j + 1.
    pub rules: RuleTable,
}

// ------------------------------------------------------------------------------------------------
// Checks

pub(super) fn variable(
    raw: RawVariable,
    must_cover: bool,
) -> std::result::Result<Variable, Invalid> {
    if raw.name.trim().is_empty() {
        return Err(Invalid::new("name", "must not be empty"));
    }
    let [lo, hi] = raw.universe;
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(Invalid::new(
            "universe",
            format!("must be [min, max] with finite min < max, got [{lo}, {hi}]"),
        ));
    }
    let n = raw.sets.len();
    if !(1..=MAX_SETS).contains(&n) {
        return Err(Invalid::new(
            "sets",
            format!("must have 1 to {MAX_SETS} sets, got {n}"),
        ));
    }
    let sets = raw
        .sets
        .into_iter()
        .enumerate()
        .map(|(k, s)| fuzzy_set(s, lo, hi).map_err(|e| e.within(&format!("sets[{k}]"))))
        .collect::<std::result::Result<Vec<_>, _>>()?;
    if must_cover {
        check_cover(&sets, lo, hi)?;
    }
    Ok(Variable {
        name: raw.name,
        description: raw.description,
        universe: raw.universe,
        sets,
    })
}

pub(super) fn fuzzy_set(
    raw: RawFuzzySet,
    lo: f64,
    hi: f64,
) -> std::result::Result<FuzzySet, Invalid> {
    let p = &raw.points;
    let want = raw.shape.point_count();
    if p.len() != want {
        return Err(Invalid::new(
            "points",
            format!(
                "a {} takes {want} points, got {}",
                raw.shape.name(),
                p.len()
            ),
        ));
    }
    if let Some(v) = p.iter().find(|v| !v.is_finite()) {
        return Err(Invalid::new("points", format!("must be finite, got {v}")));
    }
    if p.windows(2).any(|w| w[1] < w[0]) {
        return Err(Invalid::new(
            "points",
            format!("must be non-decreasing, got {p:?}"),
        ));
    }
    if let Some(v) = p.iter().find(|&&v| v < lo || v > hi) {
        return Err(Invalid::new(
            "points",
            format!("must lie inside the universe [{lo}, {hi}], got {v} in {p:?}"),
        ));
    }
    let corners = match raw.shape {
        Shape::Triangle => [p[0], p[1], p[1], p[2]],
        Shape::Trapezoid => [p[0], p[1], p[2], p[3]],
        Shape::LeftShoulder => [lo, lo, p[0], p[1]],
        Shape::RightShoulder => [p[0], p[1], hi, hi],
    };
    if corners[3] <= corners[0] {
        return Err(Invalid::new(
            "points",
            format!("the set must have a support of positive width, got {p:?}"),
        ));
    }
    Ok(FuzzySet {
        name: raw.name,
        shape: raw.shape,
        corners,
    })
}

/// Every point of `[lo, hi]` must have μ > 0 in some set. The uncovered part of the universe, if any, is a
/// union of points and intervals whose ends are set corners or universe edges, so it suffices to test the
/// corners, the edges and the midpoints between consecutive ones.
fn check_cover(sets: &[FuzzySet], lo: f64, hi: f64) -> std::result::Result<(), Invalid> {
    let mut corners: Vec<f64> = vec![lo, hi];
    corners.extend(
        sets.iter()
            .flat_map(|s| s.corners)
            .filter(|&x| x >= lo && x <= hi),
    );
    corners.sort_unstable_by(f64::total_cmp);
    corners.dedup();
    // The corners with the midpoints between them, in order.
    let mut probes = Vec::with_capacity(2 * corners.len());
    for (i, &x) in corners.iter().enumerate() {
        probes.push(x);
        if let Some(&next) = corners.get(i + 1) {
            probes.push(0.5 * (x + next));
        }
    }
    let covered = |x: f64| sets.iter().any(|s| s.membership(x) > 0.0);
    let Some(first) = probes.iter().position(|&x| !covered(x)) else {
        return Ok(());
    };
    // Report the gap: from its first uncovered probe to its last uncovered corner (or, if the last
    // uncovered probe is a midpoint, the corner after it, where coverage resumes).
    let last = probes[first..]
        .iter()
        .position(|&x| covered(x))
        .map_or(probes.len() - 1, |k| first + k - 1);
    let end = if last % 2 == 0 {
        probes[last]
    } else {
        probes.get(last + 1).copied().unwrap_or(hi)
    };
    let extent = if first % 2 == 1 {
        format!("between x = {} and x = {end}", probes[first - 1])
    } else if last > first {
        format!("at x = {} (the gap extends to x = {end})", probes[first])
    } else {
        format!("at x = {}", probes[first])
    };
    Err(Invalid::new(
        "sets",
        format!(
            "do not cover the universe [{lo}, {hi}]: no set has membership > 0 {extent} \
             (every point of an input universe must belong to some set)"
        ),
    ))
}

/// The checked table, row-major (cell `i·n1 + j`, n1 = set count of input 1), and its rule count.
pub(super) fn rule_table(
    table: &RuleTable,
    inputs: &[Variable; INPUTS],
    n_out: usize,
) -> std::result::Result<(Vec<u8>, usize), Invalid> {
    let mut cells = Vec::with_capacity(inputs.iter().map(|v| v.sets.len()).product());
    flatten_table(table, inputs, n_out, 0, "rules", &mut cells)?;
    let count = cells.iter().filter(|&&c| c != 0).count();
    if count == 0 {
        return Err(Invalid::new(
            "rules",
            "has no rule (every entry is 0 = no rule)",
        ));
    }
    Ok((cells, count))
}

fn flatten_table(
    t: &RuleTable,
    inputs: &[Variable],
    n_out: usize,
    depth: usize,
    field: &str,
    cells: &mut Vec<u8>,
) -> std::result::Result<(), Invalid> {
    let n = inputs.len();
    match t {
        RuleTable::Cell(v) if depth == n => {
            if *v < 0 || *v as u64 > n_out as u64 {
                return Err(Invalid::new(
                    field,
                    format!("must be an output set index 1..={n_out}, or 0 for no rule, got {v}"),
                ));
            }
            cells.push(*v as u8);
            Ok(())
        }
        RuleTable::Table(_) if depth == n => Err(Invalid::new(
            field,
            format!(
                "must be an output set index (the table has {n} levels, one per input), got a list"
            ),
        )),
        RuleTable::Cell(_) => Err(Invalid::new(
            field,
            level_message(inputs, depth, "got a single number"),
        )),
        RuleTable::Table(rows) => {
            let want = inputs[depth].sets.len();
            if rows.len() != want {
                return Err(Invalid::new(
                    field,
                    level_message(inputs, depth, &format!("got {} entries", rows.len())),
                ));
            }
            for (k, row) in rows.iter().enumerate() {
                flatten_table(
                    row,
                    inputs,
                    n_out,
                    depth + 1,
                    &format!("{field}[{k}]"),
                    cells,
                )?;
            }
            Ok(())
        }
    }
}

fn level_message(inputs: &[Variable], depth: usize, got: &str) -> String {
    let v = &inputs[depth];
    format!(
        "must be a list of {} entries, one per set of input {depth} `{}`, {got}",
        v.sets.len(),
        v.name
    )
}
