//! General Mamdani fuzzy inference: any number of inputs (2 to [`MAX_INPUTS`]) and one output, configured
//! from data and checked when it is built. Nothing here knows about vehicles; the HEV controller scales its
//! signals into the universes of a [`FuzzySystem`] and back.
//!
//! # Inference
//!
//! * **Membership functions**: triangles `[a, b, c]`, trapezoids `[a, b, c, d]` and open "shoulders" at the
//!   universe edges (`left_shoulder: [c, d]` is 1 from the universe minimum up to `c` and falls to 0 at `d`;
//!   `right_shoulder: [a, b]` rises from 0 at `a` to 1 at `b` and stays 1 up to the universe maximum).
//!   Every shape is stored as a trapezoid with corners `a ≤ b ≤ c ≤ d`; μ(x) = 1 on `[b, c]`, linear on
//!   `(a, b)` and `(c, d)`, 0 outside `(a, d)`. Vertical edges (`a = b` or `c = d`) are allowed.
//! * **Inputs outside their universe are clamped** to its edge before fuzzification (a shoulder set thus
//!   saturates beyond the edge, as in ADVISOR). A NaN input gives a NaN output ([`FuzzySystem::eval`]).
//! * **Premise**: min of the input memberships (AND). **Implication**: min (the rule's output set is clipped
//!   at the premise value). **Aggregation**: [`Aggregation::Max`] (standard Mamdani, the default) or
//!   [`Aggregation::Sum`] (each fired rule's clipped set counted separately, ADVISOR's `mfuzzy_*.m` formula).
//! * **Defuzzification**: centre of gravity, computed **exactly** (no sampling of the universe). With max
//!   aggregation the aggregated set is the upper envelope of clipped trapezoids, a piecewise-linear
//!   function: its breakpoints are the corners of the clipped pieces and the points where two pieces cross.
//!   Between consecutive corners every piece is one straight line; the envelope of those lines is walked
//!   left to right (the next line to take over is the steeper one that crosses first), and each linear
//!   stretch contributes its area and first moment in closed form. With sum aggregation the centroid is
//!   Σ moment_k / Σ area_k over the fired rules, each clipped trapezoid integrated in closed form.
//! * **Evaluation cost** (what is precomputed by [`FuzzySystem::new`]): per input, the sorted set corners
//!   cut the universe into cells, each with the sets that are on there (a bucket lookup finds the cell,
//!   no scan of all sets); only combinations of on sets are visited, so only rules that can fire are
//!   looked at. With max aggregation, one fired output set is integrated in closed form (a polynomial in
//!   its clip height), two or three by inclusion–exclusion over the regions under the pieces (the
//!   pairwise intersections of the output sets are tabulated as piecewise polynomials in the clip
//!   height), more by the envelope sweep above. No heap allocation. The general algorithm this replaced
//!   is kept in the tests as a reference and agrees to ~1e-14.
//! * **No rule fires**: with input sets that cover their universes (checked) and a full rule table this
//!   cannot happen. It can with a table holding `0` (no rule) or a rule list with gaps; then
//!   [`FuzzySystem::eval`] returns the midpoint of the output universe and [`FuzzySystem::try_eval`] `None`.
//!
//! # File format
//!
//! A YAML file with the common map header (`version: 1`, `name`, `description`, optional `source`,
//! `licence`, `notes`, see [`crate::map_file`]) and
//!
//! ```yaml
//! aggregation: max            # or sum; default max
//! inputs:                     # 2 .. 8 inputs, in the order eval() takes them
//!   - name: "torque_request_scaled"
//!     description: "..."      # optional
//!     universe: [1.0, 11.0]   # [min, max], min < max
//!     sets:                   # 1 .. 32 sets; together they must cover the universe (μ > 0 everywhere)
//!       - {name: "T1", shape: left_shoulder, points: [1.0, 2.0]}
//!       - {name: "T2", shape: triangle, points: [1.0, 2.0, 3.0]}
//!       - {name: "T3", shape: trapezoid, points: [2.0, 3.0, 4.0, 5.0]}
//!       - {name: "T4", shape: right_shoulder, points: [4.0, 11.0]}
//!   - name: "soc_scaled"
//!     ...
//! output:
//!   name: "engine_torque_scaled"
//!   universe: [0.0, 12.0]
//!   sets: [...]               # 1 .. 32 sets, need not cover the universe
//! rules:                      # N-dimensional table, 1-based output-set indices, 0 = no rule
//!   - [7, 6, 6, 5]            # rules[i][j]: input 0 in set i+1 AND input 1 in set j+1
//!   - ...
//! ```
//!
//! `rules` nests one list level per input (a matrix for 2 inputs, a list of matrices for 3, ...), the first
//! level indexed by input 0. Instead of `rules`, a rule list may be given:
//! `rule_list: [{when: [1, 3], then: 5}, ...]` with one 1-based set index per input (0 = that input is not
//! part of the premise) and a 1-based output set. Exactly one of the two is required. Unknown keys are
//! refused; every check failure names the field (`inputs[1].sets[3].points`, `rules[4][7]`, ...).
//!
//! # Built-in rule bases
//!
//! ADVISOR 2003's fuzzy parallel-HEV controller rule bases (efficiency, fuel use, emissions) are converted by
//! `maps/controllers/convert_ptc_fuzzy.py` into `maps/controllers/*.yaml` and embedded in the binary:
//! [`builtin_rule_bases`], [`builtin_rule_base`], [`FuzzySystem::builtin`].

mod centroid;
mod infer;
mod load;
#[cfg(test)]
mod reference;
#[cfg(test)]
mod tests;

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Invalid, Result};
use crate::map_file::{self, ComponentMap, MapInfo};
use crate::resources::ResourceKind;

use centroid::{OutputShape, PairTables};
use infer::{most_fired, InputIndex, Outcome, FEW};
use load::{rule_list, rule_table, variable};
pub use load::{RawFuzzySet, RawFuzzySystem, RawRule, RawVariable, RuleTable, Shape};

/// Most inputs a [`FuzzySystem`] may have (fixed so that evaluation needs no heap allocation).
pub const MAX_INPUTS: usize = 8;

/// Most fuzzy sets per input or output variable (fixed so that evaluation needs no heap allocation).
pub const MAX_SETS: usize = 32;

/// Most cells of a rule table (the product of the inputs' set counts), to keep a typo from asking for
/// gigabytes.
pub const MAX_RULE_CELLS: usize = 1 << 20;

/// How the clipped output sets of the fired rules are combined before defuzzification.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Aggregation {
    /// Standard Mamdani: pointwise max of the clipped sets (rules implying the same set count once, at their
    /// strongest); the centroid of that envelope.
    #[default]
    Max,
    /// Each fired rule's clipped set counted separately: Σ moment / Σ area over the rules. ADVISOR's
    /// `mfuzzy_*.m` compute exactly this ("centre of gravity over fired rules").
    Sum,
}

// ------------------------------------------------------------------------------------------------
// Validated form

/// A checked fuzzy set: a membership function stored as trapezoid corners `a ≤ b ≤ c ≤ d`, `a < d`.
#[derive(Debug, Clone, PartialEq)]
pub struct FuzzySet {
    name: String,
    shape: Shape,
    corners: [f64; 4],
}

impl FuzzySet {
    /// The set's label.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The shape it was written as.
    pub fn shape(&self) -> Shape {
        self.shape
    }

    /// Trapezoid corners `[a, b, c, d]`: μ = 0 outside `(a, d)`, 1 on `[b, c]`, linear in between.
    pub fn corners(&self) -> [f64; 4] {
        self.corners
    }

    /// Membership μ(x) in [0, 1] (x is not clamped here).
    #[inline]
    pub fn membership(&self, x: f64) -> f64 {
        membership(&self.corners, x)
    }
}

#[inline]
fn membership(k: &[f64; 4], x: f64) -> f64 {
    let [a, b, c, d] = *k;
    if x >= b && x <= c {
        1.0
    } else if x > a && x < b {
        (x - a) / (b - a)
    } else if x > c && x < d {
        (d - x) / (d - c)
    } else {
        0.0
    }
}

/// A checked input or output variable: a universe `[min, max]` and its fuzzy sets.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    name: String,
    description: String,
    universe: [f64; 2],
    sets: Vec<FuzzySet>,
}

impl Variable {
    /// The variable's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// What it means (documentation only; may be empty).
    pub fn description(&self) -> &str {
        &self.description
    }

    /// `[min, max]` of the universe.
    pub fn universe(&self) -> [f64; 2] {
        self.universe
    }

    /// The fuzzy sets (rule indices are 1-based into this list).
    pub fn sets(&self) -> &[FuzzySet] {
        &self.sets
    }

    #[cfg(test)]
    fn clamp(&self, x: f64) -> f64 {
        x.clamp(self.universe[0], self.universe[1])
    }
}

/// One rule of the list form, checked: 1-based set per input (0 = not in the premise), 0-based output set.
#[derive(Debug, Clone, PartialEq)]
struct Rule {
    when: [u8; MAX_INPUTS],
    then: u8,
}

#[derive(Debug, Clone, PartialEq)]
enum Rules {
    /// Row-major N-dimensional table of 1-based output indices (0 = no rule); `strides[i]` steps input i.
    Table {
        strides: [usize; MAX_INPUTS],
        cells: Vec<u8>,
    },
    List(Vec<Rule>),
}

/// A checked Mamdani fuzzy system (see the [module documentation](self) for the inference and the format).
///
/// Built by [`FuzzySystem::new`] from a [`RawFuzzySystem`], by deserialisation (which goes through the same
/// checks), from YAML text ([`FuzzySystem::from_yaml`]) or from a built-in name ([`FuzzySystem::builtin`]).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "RawFuzzySystem")]
pub struct FuzzySystem {
    info: MapInfo,
    aggregation: Aggregation,
    inputs: Vec<Variable>,
    output: Variable,
    rules: Rules,
    rule_count: usize,
    /// Per input, the sets that can be "on" at a value (built from `inputs` and `rules`).
    index: Vec<InputIndex>,
    /// The output sets' corners with their edge slopes (built from `output`).
    shapes: Vec<OutputShape>,
    /// At most [`FEW`] distinct output sets can fire at once.
    few_fired: bool,
    /// Pairwise intersections of the output sets (built from `shapes`; `None` for many output sets).
    pairs: Option<PairTables>,
}

impl ComponentMap for FuzzySystem {
    const KIND: ResourceKind = ResourceKind::RuleBase;
    type Raw = RawFuzzySystem;
    fn from_raw(raw: RawFuzzySystem) -> std::result::Result<Self, Invalid> {
        FuzzySystem::new(raw)
    }
}

impl TryFrom<RawFuzzySystem> for FuzzySystem {
    type Error = Invalid;
    fn try_from(raw: RawFuzzySystem) -> std::result::Result<Self, Invalid> {
        FuzzySystem::new(raw)
    }
}

impl FuzzySystem {
    /// Check a raw system and build it. Refused (with the field named): a header that is not version 1 or
    /// has no name; fewer than 2 or more than [`MAX_INPUTS`] inputs; a universe that is not finite with
    /// `min < max`; no sets or more than [`MAX_SETS`]; set points of the wrong count for the shape, not
    /// finite, decreasing, degenerate (`a = d`) or outside the universe; input sets that leave a point of
    /// their universe with zero membership in every set; both or neither of `rules` / `rule_list`; a rule
    /// table whose shape does not match the inputs' set counts or whose entries are outside `0..=n_out`; a
    /// rule list entry with the wrong number of inputs, an index out of range or an empty premise; no rule
    /// at all.
    pub fn new(raw: RawFuzzySystem) -> std::result::Result<Self, Invalid> {
        let info = MapInfo::new(
            raw.version,
            raw.name,
            raw.description,
            raw.source,
            raw.licence,
            raw.notes,
        )?;
        let n = raw.inputs.len();
        if !(2..=MAX_INPUTS).contains(&n) {
            return Err(Invalid::new(
                "inputs",
                format!("must have 2 to {MAX_INPUTS} inputs, got {n}"),
            ));
        }
        let inputs = raw
            .inputs
            .into_iter()
            .enumerate()
            .map(|(i, v)| variable(v, true).map_err(|e| e.within(&format!("inputs[{i}]"))))
            .collect::<std::result::Result<Vec<_>, _>>()?;
        let output = variable(raw.output, false).map_err(|e| e.within("output"))?;
        let n_out = output.sets.len();
        let (rules, rule_count) = match (raw.rules, raw.rule_list) {
            (Some(table), None) => rule_table(&table, &inputs, n_out)?,
            (None, Some(list)) => rule_list(&list, &inputs, n_out)?,
            (Some(_), Some(_)) => {
                return Err(Invalid::new(
                    "rules",
                    "give either `rules` (a table) or `rule_list`, not both",
                ))
            }
            (None, None) => {
                return Err(Invalid::new(
                    "rules",
                    "missing: give the rules as a table (`rules`) or a list (`rule_list`)",
                ))
            }
        };
        let index: Vec<InputIndex> = inputs
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let stride = match &rules {
                    Rules::Table { strides, .. } => strides[i],
                    Rules::List(_) => 0,
                };
                InputIndex::new(v, stride)
            })
            .collect();
        let shapes: Vec<OutputShape> = output.sets.iter().map(OutputShape::new).collect();
        let pairs = PairTables::new(&shapes);
        let few_fired = most_fired(&index, &rules, n_out) <= FEW;
        Ok(Self {
            info,
            aggregation: raw.aggregation,
            inputs,
            output,
            rules,
            rule_count,
            index,
            shapes,
            few_fired,
            pairs,
        })
    }

    /// Parse and check a system from YAML text; `file` names it in errors ([`Error::Data`] with the field).
    pub fn from_yaml(text: &str, file: &str) -> Result<Self> {
        map_file::parse(text, file)
    }

    /// A built-in rule base by name (see [`crate::resources`]), ignoring ASCII case.
    pub fn builtin(name: &str) -> Result<Self> {
        map_file::load_builtin(name)
    }

    /// Load from a built-in name or a file, as every map file is loaded ([`map_file::load`]).
    pub fn load(name_or_path: &str, base_dir: &Path) -> Result<Self> {
        map_file::load(name_or_path, base_dir)
    }

    /// Name, description and provenance.
    pub fn info(&self) -> &MapInfo {
        &self.info
    }

    /// The aggregation method.
    pub fn aggregation(&self) -> Aggregation {
        self.aggregation
    }

    /// The input variables, in the order [`FuzzySystem::eval`] takes them.
    pub fn inputs(&self) -> &[Variable] {
        &self.inputs
    }

    /// The output variable.
    pub fn output(&self) -> &Variable {
        &self.output
    }

    /// Number of rules (non-zero table cells, or list entries).
    pub fn rule_count(&self) -> usize {
        self.rule_count
    }

    /// The crisp output for `inputs` (one value per input variable, in order).
    ///
    /// Inputs outside their universe are clamped to it. Returns NaN if `inputs` has the wrong length or
    /// holds a NaN, and the midpoint of the output universe if no rule fires (impossible with a full rule
    /// table, since the input sets cover their universes). Never allocates.
    pub fn eval(&self, inputs: &[f64]) -> f64 {
        self.crisp(self.infer(inputs))
    }

    /// [`FuzzySystem::eval`] for a two-input system, without building a slice: `eval2(x0, x1)` is
    /// `eval(&[x0, x1])` (NaN for a system with another number of inputs). Never allocates.
    #[inline]
    pub fn eval2(&self, x0: f64, x1: f64) -> f64 {
        if self.index.len() != 2 {
            return f64::NAN;
        }
        self.crisp(self.infer_n(&[x0, x1]))
    }

    /// Like [`FuzzySystem::eval`], but `None` where `eval` would return NaN or the no-rule fallback.
    pub fn try_eval(&self, inputs: &[f64]) -> Option<f64> {
        match self.infer(inputs) {
            Outcome::Value(v) => Some(v),
            _ => None,
        }
    }

    #[inline]
    fn crisp(&self, outcome: Outcome) -> f64 {
        match outcome {
            Outcome::Value(v) => v,
            Outcome::NoRuleFired => 0.5 * (self.output.universe[0] + self.output.universe[1]),
            Outcome::BadInput => f64::NAN,
        }
    }
}
