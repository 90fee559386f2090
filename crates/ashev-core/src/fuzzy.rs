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
//! `licence`, `notes`, see [`crate::maps`]) and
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

use std::fmt;
use std::path::Path;

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};

use crate::error::{join_field, Error, Invalid, Result};
use crate::maps::{MapInfo, Source};

/// Most inputs a [`FuzzySystem`] may have (fixed so that evaluation needs no heap allocation).
pub const MAX_INPUTS: usize = 8;

/// Most fuzzy sets per input or output variable (fixed so that evaluation needs no heap allocation).
pub const MAX_SETS: usize = 32;

/// Most cells of a rule table (the product of the inputs' set counts), to keep a typo from asking for
/// gigabytes.
pub const MAX_RULE_CELLS: usize = 1 << 20;

// ------------------------------------------------------------------------------------------------
// Built-in rule bases

const BUILTIN_RULE_BASES: [(&str, &str); 3] = [
    (
        "fuzzy_efficiency",
        include_str!("../../../maps/controllers/fuzzy_efficiency.yaml"),
    ),
    (
        "fuzzy_fuel",
        include_str!("../../../maps/controllers/fuzzy_fuel.yaml"),
    ),
    (
        "fuzzy_emissions",
        include_str!("../../../maps/controllers/fuzzy_emissions.yaml"),
    ),
];

/// The built-in rule bases as `(name, YAML text)` pairs: ADVISOR's fuzzy parallel-HEV controller in
/// efficiency mode (`fuzzy_efficiency`), fuel-use mode (`fuzzy_fuel`) and emissions mode
/// (`fuzzy_emissions`). Each text parses with [`FuzzySystem::from_yaml`]; its `description` key is the
/// one-line summary.
pub fn builtin_rule_bases() -> &'static [(&'static str, &'static str)] {
    &BUILTIN_RULE_BASES
}

/// The YAML text of a built-in rule base; `name` is matched ignoring ASCII case.
pub fn builtin_rule_base(name: &str) -> Option<&'static str> {
    BUILTIN_RULE_BASES
        .iter()
        .find(|(n, _)| n.eq_ignore_ascii_case(name))
        .map(|(_, t)| *t)
}

/// The repository path of a built-in rule base (used as the file name in error messages).
fn builtin_file(name: &str) -> String {
    format!("maps/controllers/{name}.yaml")
}

// ------------------------------------------------------------------------------------------------
// File form (raw twins)

/// The shape of a membership function as written in a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// `points: [a, b, c]`, `a ≤ b ≤ c`, `a < c`: 0 at `a`, 1 at `b`, 0 at `c`.
    Triangle,
    /// `points: [a, b, c, d]`, `a ≤ b ≤ c ≤ d`, `a < d`: 0 at `a`, 1 on `[b, c]`, 0 at `d`.
    Trapezoid,
    /// `points: [c, d]`, `c ≤ d`: 1 from the universe minimum up to `c`, 0 from `d` on (open to the left:
    /// inputs below the universe are clamped, so the set saturates there).
    LeftShoulder,
    /// `points: [a, b]`, `a ≤ b`: 0 up to `a`, 1 from `b` to the universe maximum (open to the right).
    RightShoulder,
}

impl Shape {
    /// Number of `points` the shape takes.
    pub fn point_count(self) -> usize {
        match self {
            Shape::Triangle => 3,
            Shape::Trapezoid => 4,
            Shape::LeftShoulder | Shape::RightShoulder => 2,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Shape::Triangle => "triangle",
            Shape::Trapezoid => "trapezoid",
            Shape::LeftShoulder => "left_shoulder",
            Shape::RightShoulder => "right_shoulder",
        }
    }
}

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

/// One rule of a `rule_list`, as written.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRule {
    /// One 1-based set index per input; 0 leaves that input out of the premise.
    pub when: Vec<u32>,
    /// The 1-based index of the output set the rule implies.
    pub then: u32,
}

/// An N-dimensional rule table as written: nested lists (one level per input) of 1-based output-set
/// indices, 0 meaning "no rule".
///
/// Deserialises from an integer (a cell) or a list of tables; a fractional number is refused with the
/// path of the cell. Shape and index range are checked by [`FuzzySystem::new`].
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

/// A fuzzy-system file as written, not yet checked (raw twin of [`FuzzySystem`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFuzzySystem {
    /// File format version, must be 1.
    pub version: u32,
    /// Name of the rule base.
    pub name: String,
    /// One-line description.
    pub description: String,
    /// Provenance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<Source>,
    /// Licence notice of the data, verbatim.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub licence: Option<String>,
    /// Notes on conversions and choices.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
    /// Aggregation of the clipped output sets (default max).
    #[serde(default)]
    pub aggregation: Aggregation,
    /// Input variables, in the order [`FuzzySystem::eval`] takes their values.
    pub inputs: Vec<RawVariable>,
    /// The output variable.
    pub output: RawVariable,
    /// Rules as an N-dimensional table (exclusive with `rule_list`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rules: Option<RuleTable>,
    /// Rules as a list (exclusive with `rules`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rule_list: Option<Vec<RawRule>>,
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
        let raw: RawFuzzySystem = serde_yaml::from_str(text).map_err(|e| yaml_error(file, &e))?;
        FuzzySystem::new(raw).map_err(|e| e.in_file(file))
    }

    /// A built-in rule base by name (see [`builtin_rule_bases`]), ignoring ASCII case.
    pub fn builtin(name: &str) -> Result<Self> {
        match BUILTIN_RULE_BASES
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name))
        {
            Some((n, text)) => FuzzySystem::from_yaml(text, &builtin_file(n)),
            None => Err(Error::Data {
                file: name.to_string(),
                field: "rule_base".to_string(),
                message: format!(
                    "no built-in fuzzy rule base named `{name}` (built-in: {})",
                    BUILTIN_RULE_BASES
                        .iter()
                        .map(|(n, _)| *n)
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            }),
        }
    }

    /// Load from a built-in name or a file: `name_or_path` is a built-in unless it contains `/` or `\` or
    /// ends in `.yaml`/`.yml`; a path is relative to `base_dir` unless absolute.
    pub fn load(name_or_path: &str, base_dir: &Path) -> Result<Self> {
        let is_path = name_or_path.contains('/')
            || name_or_path.contains('\\')
            || name_or_path.ends_with(".yaml")
            || name_or_path.ends_with(".yml");
        if !is_path {
            return FuzzySystem::builtin(name_or_path);
        }
        let path = base_dir.join(name_or_path);
        let text = std::fs::read_to_string(&path).map_err(|source| Error::Io {
            path: path.clone(),
            source,
        })?;
        FuzzySystem::from_yaml(&text, &path.display().to_string())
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

    /// [`FuzzySystem::infer_n`] for a slice (dispatch on its length, which must be the input count).
    fn infer(&self, inputs: &[f64]) -> Outcome {
        if inputs.len() != self.index.len() {
            return Outcome::BadInput;
        }
        macro_rules! dispatch {
            ($($n:literal)*) => {
                match inputs.len() {
                    $($n => self.infer_n::<$n>(inputs.try_into().expect("length checked")),)*
                    _ => Outcome::BadInput,
                }
            };
        }
        const _: () = assert!(MAX_INPUTS == 8, "extend the dispatch below");
        dispatch!(2 3 4 5 6 7 8)
    }

    /// The inference for `N` inputs (`N` = the system's input count).
    ///
    /// Fuzzification looks each input up in its [`InputIndex`] (a binary search over the sorted set
    /// corners), which yields exactly the sets with μ > 0 there, usually two. Only combinations of those can
    /// fire; for a rule table they are visited in the order of the table's cells (last input fastest, set
    /// indices ascending), for a rule list the list is scanned.
    #[inline]
    fn infer_n<const N: usize>(&self, inputs: &[f64; N]) -> Outcome {
        let mut x = [0.0f64; N];
        let mut on: [&[Term]; N] = [&[]; N];
        for i in 0..N {
            if inputs[i].is_nan() {
                return Outcome::BadInput;
            }
            let index = &self.index[i];
            x[i] = inputs[i].clamp(index.lo, index.hi);
            on[i] = index.on(x[i]);
            if on[i].is_empty() {
                // Cannot happen: the sets cover the universe (checked at construction).
                return Outcome::NoRuleFired;
            }
        }
        if self.few_fired {
            self.fire::<N, FEW, { 4 * FEW }>(&x, &on)
        } else {
            self.fire::<N, MAX_SETS, { 4 * MAX_SETS }>(&x, &on)
        }
    }

    /// Rules and defuzzification, with room for `C` distinct fired output sets (`E` = 4·`C`).
    #[inline]
    fn fire<const N: usize, const C: usize, const E: usize>(
        &self,
        x: &[f64; N],
        on: &[&[Term]; N],
    ) -> Outcome {
        let mut fired = Fired::<C>::new(self.aggregation);
        match &self.rules {
            Rules::Table { cells, .. } if N == 2 => {
                for t0 in on[0] {
                    let m0 = t0.mu(x[0]);
                    for t1 in on[1] {
                        let w = m0.min(t1.mu(x[1]));
                        if let Some(&out) = cells.get((t0.offset + t1.offset) as usize) {
                            if out != 0 {
                                fired.fire(&self.shapes, out - 1, w);
                            }
                        }
                    }
                }
            }
            Rules::Table { cells, .. } => {
                // Odometer over the combinations of "on" sets, with the running premise (min) and cell
                // offset of each prefix: premise[i] = min of the memberships of inputs 0..=i.
                let mut pos = [0usize; N];
                let mut premise = [0.0f64; N];
                let mut offset = [0u32; N];
                let mut from = 0;
                'combinations: loop {
                    for i in from..N {
                        let t = &on[i][pos[i]];
                        let m = t.mu(x[i]);
                        let (w0, o0) = if i == 0 {
                            (f64::INFINITY, 0)
                        } else {
                            (premise[i - 1], offset[i - 1])
                        };
                        premise[i] = w0.min(m);
                        offset[i] = o0 + t.offset;
                    }
                    if let Some(&out) = cells.get(offset[N - 1] as usize) {
                        if out != 0 {
                            fired.fire(&self.shapes, out - 1, premise[N - 1]);
                        }
                    }
                    let mut i = N;
                    loop {
                        if i == 0 {
                            break 'combinations;
                        }
                        i -= 1;
                        pos[i] += 1;
                        if pos[i] < on[i].len() {
                            break;
                        }
                        pos[i] = 0;
                    }
                    from = i;
                }
            }
            Rules::List(list) => {
                let mut mu = [[0.0f64; MAX_SETS]; N];
                for i in 0..N {
                    for t in on[i] {
                        mu[i][t.set as usize] = t.mu(x[i]);
                    }
                }
                for r in list {
                    let mut w = f64::INFINITY;
                    for (&k, m) in r.when[..N].iter().zip(&mu) {
                        if k != 0 {
                            w = w.min(m[k as usize - 1]);
                        }
                    }
                    fired.fire(&self.shapes, r.then, w);
                }
            }
        }
        fired.centroid::<E>(&self.shapes, self.pairs.as_ref())
    }
}

/// Room for fired output sets on the fast path: systems that cannot fire more distinct output sets than
/// this at once (the ADVISOR rule bases: two sets per input are on, so at most 4 rules fire) use buffers
/// of this size, others [`MAX_SETS`].
const FEW: usize = 4;

/// Most distinct output sets that can fire at once: the output set count, the product of the inputs'
/// largest on-set counts (rule table), the rule count (rule list).
fn most_fired(index: &[InputIndex], rules: &Rules, n_out: usize) -> usize {
    let combinations = match rules {
        Rules::Table { .. } => index
            .iter()
            .map(InputIndex::most_on)
            .fold(1usize, usize::saturating_mul),
        Rules::List(list) => list.len(),
    };
    combinations.min(n_out)
}

enum Outcome {
    Value(f64),
    NoRuleFired,
    BadInput,
}

// ------------------------------------------------------------------------------------------------
// Precomputed lookup

/// Where the sets of one input are "on" (μ > 0), built once by [`FuzzySystem::new`].
///
/// The universe edges and all set corners, sorted and without repeats, cut the universe into cells:
/// cell `2j` is the point `breaks[j]`, cell `2j + 1` the open interval `(breaks[j], breaks[j + 1])`. On an
/// open cell every set is either 0 throughout or one straight piece that is > 0 throughout (its corners
/// are not inside the cell), so each cell stores the sets that are on there, with their line.
///
/// The break at or after `x` is found from a bucket table: `bucket[g]` is the first break at or after the
/// left end of the g-th of equal buckets over the universe, corrected by stepping over the breaks between
/// (none when the breaks are evenly spaced, as in the ADVISOR rule bases).
#[derive(Debug, Clone, PartialEq)]
struct InputIndex {
    lo: f64,
    hi: f64,
    breaks: Vec<f64>,
    /// Buckets per unit of x.
    buckets_per_x: f64,
    bucket: Vec<u32>,
    /// The terms of cell `c` are `terms[first[c]..first[c + 1]]`.
    first: Vec<u32>,
    terms: Vec<Term>,
}

/// A set that is on in a cell, with its membership there.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Term {
    /// μ(x) = level + slope·(x − at) on the cell.
    level: f64,
    slope: f64,
    at: f64,
    /// The set's index in its variable, times the input's rule-table stride (0 for a rule list).
    offset: u32,
    /// The set's index in its variable.
    set: u8,
}

impl Term {
    #[inline]
    fn mu(&self, x: f64) -> f64 {
        self.level + self.slope * (x - self.at)
    }
}

impl InputIndex {
    fn new(var: &Variable, stride: usize) -> Self {
        let [lo, hi] = var.universe;
        let mut breaks = vec![lo, hi];
        breaks.extend(var.sets.iter().flat_map(|s| s.corners));
        breaks.sort_unstable_by(f64::total_cmp);
        breaks.dedup();
        let mut first = vec![0u32];
        let mut terms = Vec::new();
        for (j, &x) in breaks.iter().enumerate() {
            let term = |k: usize, level, slope, at| Term {
                level,
                slope,
                at,
                offset: (k * stride) as u32,
                set: k as u8,
            };
            // The point: its exact membership, as a constant.
            for (k, s) in var.sets.iter().enumerate() {
                let m = s.membership(x);
                if m > 0.0 {
                    terms.push(term(k, m, 0.0, 0.0));
                }
            }
            first.push(terms.len() as u32);
            // The open interval to the next break.
            let Some(&r) = breaks.get(j + 1) else {
                break;
            };
            let mid = 0.5 * (x + r);
            for (k, s) in var.sets.iter().enumerate() {
                let [a, b, c, d] = s.corners;
                if mid <= a || mid >= d {
                    continue;
                }
                terms.push(if mid < b {
                    term(k, 0.0, 1.0 / (b - a), a)
                } else if mid > c {
                    term(k, 0.0, -1.0 / (d - c), d)
                } else {
                    term(k, 1.0, 0.0, 0.0)
                });
            }
            first.push(terms.len() as u32);
        }
        let n_buckets = (4 * breaks.len()).min(4096);
        let buckets_per_x = n_buckets as f64 / (hi - lo);
        let bucket = (0..n_buckets)
            .map(|g| breaks.partition_point(|&b| b < lo + g as f64 / buckets_per_x) as u32)
            .collect();
        Self {
            lo,
            hi,
            breaks,
            buckets_per_x,
            bucket,
            first,
            terms,
        }
    }

    /// The sets that are on at `x` (clamped into the universe).
    #[inline]
    fn on(&self, x: f64) -> &[Term] {
        // k = the first break ≥ x; x ≤ hi = the last break, and x = lo if k = 0. The bucket's guess is
        // corrected both ways, so rounding in the bucket arithmetic cannot make it wrong.
        // (Through i32: a saturating f64 → i32 cast is much cheaper than f64 → usize.)
        let g = (((x - self.lo) * self.buckets_per_x) as i32).max(0) as usize;
        let breaks = &self.breaks[..];
        let mut k = self.bucket[g.min(self.bucket.len() - 1)] as usize;
        while k > 0 && breaks[k - 1] >= x {
            k -= 1;
        }
        while k + 1 < breaks.len() && breaks[k] < x {
            k += 1;
        }
        let cell = if breaks[k] == x {
            2 * k
        } else {
            (2 * k).saturating_sub(1)
        };
        match (self.first.get(cell), self.first.get(cell + 1)) {
            (Some(&s), Some(&e)) => &self.terms[s as usize..e as usize],
            _ => &[],
        }
    }

    /// The most sets on in one cell.
    fn most_on(&self) -> usize {
        self.first
            .windows(2)
            .map(|w| (w[1] - w[0]) as usize)
            .max()
            .unwrap_or(0)
    }
}

/// An output set's corners, the widths of its edges (`rise` = b − a, `fall` = d − c: at height y the set's
/// region spans `[a + y·rise, d − y·fall]`) and their slopes (1/rise and 1/fall; unused when an edge is
/// vertical).
///
/// Clipped at h, the set's area is `h·(area1 + h·area2)` and its moment `h·(moment1 + h·(moment2 +
/// h·moment3))`: ∫₀ʰ (U − L) dy and ∫₀ʰ (U² − L²)/2 dy with L = a + y·rise, U = d − y·fall.
#[derive(Debug, Clone, Copy, PartialEq)]
struct OutputShape {
    corners: [f64; 4],
    rise: f64,
    fall: f64,
    rise_slope: f64,
    fall_slope: f64,
    area1: f64,
    area2: f64,
    moment1: f64,
    moment2: f64,
    moment3: f64,
}

impl OutputShape {
    fn new(set: &FuzzySet) -> Self {
        let [a, b, c, d] = set.corners;
        let (rise, fall) = (b - a, d - c);
        Self {
            corners: set.corners,
            rise,
            fall,
            rise_slope: 1.0 / rise,
            fall_slope: 1.0 / fall,
            area1: d - a,
            area2: -0.5 * (rise + fall),
            moment1: 0.5 * (d * d - a * a),
            moment2: -0.5 * (d * fall + a * rise),
            moment3: (fall * fall - rise * rise) / 6.0,
        }
    }

    /// Area and first moment of the set clipped at `h`, in closed form.
    #[inline]
    fn clipped_moments(&self, h: f64) -> (f64, f64) {
        (
            h * (self.area1 + h * self.area2),
            h * (self.moment1 + h * (self.moment2 + h * self.moment3)),
        )
    }
}

// ------------------------------------------------------------------------------------------------
// Aggregation and exact defuzzification

/// Collects the fired rules: the distinct output sets fired with their strongest firing (max, up to `C`
/// of them, in the order they first fired), or running area and moment (sum, in firing order).
struct Fired<const C: usize> {
    aggregation: Aggregation,
    pieces: [(u8, f64); C],
    n: usize,
    area: f64,
    moment: f64,
}

impl<const C: usize> Fired<C> {
    #[inline]
    fn new(aggregation: Aggregation) -> Self {
        Self {
            aggregation,
            pieces: [(0, 0.0); C],
            n: 0,
            area: 0.0,
            moment: 0.0,
        }
    }

    #[inline(always)]
    fn fire(&mut self, shapes: &[OutputShape], out: u8, w: f64) {
        if w <= 0.0 {
            return;
        }
        match self.aggregation {
            Aggregation::Max => {
                for (k, h) in &mut self.pieces[..self.n] {
                    if *k == out {
                        *h = h.max(w);
                        return;
                    }
                }
                // C is at least the most distinct output sets the system can fire (`most_fired`).
                self.pieces[self.n] = (out, w);
                self.n += 1;
            }
            Aggregation::Sum => {
                let (a, m) = shapes[out as usize].clipped_moments(w);
                self.area += a;
                self.moment += m;
            }
        }
    }

    #[inline]
    fn centroid<const E: usize>(
        &self,
        shapes: &[OutputShape],
        pairs: Option<&PairTables>,
    ) -> Outcome {
        let (area, moment) = match self.aggregation {
            Aggregation::Sum => (self.area, self.moment),
            Aggregation::Max => match self.pieces[..self.n] {
                [] => return Outcome::NoRuleFired,
                [(k, h)] => shapes[k as usize].clipped_moments(h),
                [p, q] => union2(shapes, pairs, p, q),
                [p, q, r] => union3(shapes, p, q, r),
                ref pieces => envelope::<C, E>(shapes, pieces),
            },
        };
        if area > 0.0 && area.is_finite() && moment.is_finite() {
            Outcome::Value(moment / area)
        } else {
            Outcome::NoRuleFired
        }
    }
}

/// Area and first moment ∫x·y dx of the straight segment from `(x0, y0)` to `(x1, y1)` down to y = 0.
#[cfg(test)]
fn segment_moments(x0: f64, y0: f64, x1: f64, y1: f64) -> (f64, f64) {
    let w = x1 - x0;
    (
        0.5 * w * (y0 + y1),
        w * (x0 * (2.0 * y0 + y1) + x1 * (y0 + 2.0 * y1)) / 6.0,
    )
}

/// Corners `[a, b', c', d]` of a trapezoid clipped at height `h` (μ = h on `[b', c']`).
#[inline]
fn clipped_corners(k: &[f64; 4], h: f64) -> [f64; 4] {
    let [a, b, c, d] = *k;
    [a, a + h * (b - a), d - h * (d - c), d]
}

/// Area and first moment of one trapezoid clipped at height `h`, in closed form (the reference's form of
/// [`OutputShape::clipped_moments`]).
#[cfg(test)]
fn clipped_moments(k: &[f64; 4], h: f64) -> (f64, f64) {
    let [a, b, c, d] = clipped_corners(k, h);
    let (a1, m1) = segment_moments(a, 0.0, b, h);
    let (a2, m2) = segment_moments(b, h, c, h);
    let (a3, m3) = segment_moments(c, h, d, 0.0);
    (a1 + a2 + a3, m1 + m2 + m3)
}

/// Output systems with at most this many sets get [`PairTables`] (at most 120 pairs).
const MAX_TABULATED_SETS: usize = 16;

/// The area and moment of the intersection of two output sets' regions clipped at H, as functions of H
/// in [0, 1], tabulated at construction for every pair (see [`intersection_moments`] for the geometry).
///
/// On each segment of H between the heights where the two sets' rising (or falling) edges cross, or where
/// the intersection closes, the slice `[L, U]` has ends linear in H, so the cumulative area is quadratic
/// and the cumulative moment cubic in H.
#[derive(Debug, Clone, PartialEq)]
struct PairTables {
    n_sets: usize,
    /// The segments of pair (p, q), p < q, are `segments[first[p·n + q]..first[p·n + q + 1]]`.
    first: Vec<u32>,
    segments: Vec<PairSegment>,
}

/// From height `y0` on (t = H − y0): L = l0 + l_slope·t, U = u0 + u_slope·t; area and moment up to y0.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PairSegment {
    y0: f64,
    area0: f64,
    moment0: f64,
    l0: f64,
    u0: f64,
    l_slope: f64,
    u_slope: f64,
}

impl PairSegment {
    #[inline]
    fn moments(&self, h: f64) -> (f64, f64) {
        let t = h - self.y0;
        let (l, u, dl, du) = (self.l0, self.u0, self.l_slope, self.u_slope);
        let width = u - l;
        (
            self.area0 + t * (width + 0.5 * t * (du - dl)),
            self.moment0
                + 0.5
                    * t
                    * ((u * u - l * l) + t * ((u * du - l * dl) + t * (du * du - dl * dl) / 3.0)),
        )
    }
}

impl PairTables {
    fn new(shapes: &[OutputShape]) -> Option<Self> {
        let n = shapes.len();
        if n > MAX_TABULATED_SETS {
            return None;
        }
        let mut first = vec![0u32];
        let mut segments = Vec::new();
        for p in 0..n {
            for q in 0..n {
                if p < q {
                    pair_segments(&shapes[p], &shapes[q], &mut segments);
                }
                first.push(segments.len() as u32);
            }
        }
        Some(Self {
            n_sets: n,
            first,
            segments,
        })
    }

    /// Area and moment of the intersection of sets p ≠ q clipped at h ∈ (0, 1].
    #[inline]
    fn moments(&self, p: u8, q: u8, h: f64) -> (f64, f64) {
        let (p, q) = (p.min(q) as usize, p.max(q) as usize);
        let i = p * self.n_sets + q;
        let (s, e) = (self.first[i] as usize, self.first[i + 1] as usize);
        let segments = &self.segments[s..e];
        // The last segment starting at or below h (the first starts at 0).
        let k = segments[1..].iter().take_while(|g| g.y0 <= h).count();
        segments[k].moments(h)
    }
}

/// The segments of the intersection of sets p and q over heights [0, 1] (see [`PairTables`]).
fn pair_segments(p: &OutputShape, q: &OutputShape, out: &mut Vec<PairSegment>) {
    // Each end is the max (L) or min (U) of two lines in y; at a height, take the active line.
    let lower = |y: f64| {
        let (lp, lq) = (p.corners[0] + y * p.rise, q.corners[0] + y * q.rise);
        if lp > lq || (lp == lq && p.rise >= q.rise) {
            (lp, p.rise)
        } else {
            (lq, q.rise)
        }
    };
    let upper = |y: f64| {
        let (up, uq) = (p.corners[3] - y * p.fall, q.corners[3] - y * q.fall);
        if up < uq || (up == uq && p.fall >= q.fall) {
            (up, -p.fall)
        } else {
            (uq, -q.fall)
        }
    };
    let mut ys = vec![0.0];
    for y in [
        (q.corners[0] - p.corners[0]) / (p.rise - q.rise),
        (q.corners[3] - p.corners[3]) / (q.fall - p.fall),
    ] {
        if y > 0.0 && y < 1.0 {
            ys.push(y);
        }
    }
    ys.sort_by(f64::total_cmp);
    ys.push(1.0);
    let empty = |y0, area0, moment0| PairSegment {
        y0,
        area0,
        moment0,
        l0: 0.0,
        u0: 0.0,
        l_slope: 0.0,
        u_slope: 0.0,
    };
    let (mut area, mut moment) = (0.0, 0.0);
    for w in ys.windows(2) {
        let (y0, y1) = (w[0], w[1]);
        // Values at y0 and slopes of the lines active on (y0, y1).
        let mid = 0.5 * (y0 + y1);
        let (l0, u0) = (lower(y0).0, upper(y0).0);
        if u0 <= l0 {
            out.push(empty(y0, area, moment));
            return;
        }
        let seg = PairSegment {
            y0,
            area0: area,
            moment0: moment,
            l0,
            u0,
            l_slope: lower(mid).1,
            u_slope: upper(mid).1,
        };
        out.push(seg);
        // Where the slice closes, if inside this segment: empty from there on.
        let closing = seg.l_slope - seg.u_slope;
        if closing > 0.0 && y0 + (u0 - l0) / closing < y1 {
            let y = y0 + (u0 - l0) / closing;
            let (a, m) = seg.moments(y);
            out.push(empty(y, a, m));
            return;
        }
        (area, moment) = seg.moments(y1);
    }
}

/// [`envelope`] of two clipped sets (set, height), by inclusion–exclusion: the region under the envelope
/// is the union of the regions under the two pieces, so its area and moment are those of the pieces minus
/// those of their intersection ([`intersection_moments`]).
/// The intersection comes from `pairs` if tabulated.
#[inline]
fn union2(
    shapes: &[OutputShape],
    pairs: Option<&PairTables>,
    p: (u8, f64),
    q: (u8, f64),
) -> (f64, f64) {
    let (sp, sq) = (&shapes[p.0 as usize], &shapes[q.0 as usize]);
    let (a1, m1) = sp.clipped_moments(p.1);
    let (a2, m2) = sq.clipped_moments(q.1);
    let h = p.1.min(q.1);
    let (a12, m12) = match pairs {
        Some(t) => t.moments(p.0, q.0, h),
        None => intersection_moments([sp, sq], h),
    };
    (a1 + a2 - a12, m1 + m2 - m12)
}

/// [`envelope`] of three clipped sets, by inclusion–exclusion (see [`union2`]).
fn union3(shapes: &[OutputShape], p: (u8, f64), q: (u8, f64), r: (u8, f64)) -> (f64, f64) {
    let (sp, sq, sr) = (
        &shapes[p.0 as usize],
        &shapes[q.0 as usize],
        &shapes[r.0 as usize],
    );
    let (mut area, mut moment) = (0.0, 0.0);
    for (s, h) in [(sp, p.1), (sq, q.1), (sr, r.1)] {
        let (a, m) = s.clipped_moments(h);
        area += a;
        moment += m;
    }
    for (s, t, h) in [
        (sp, sq, p.1.min(q.1)),
        (sp, sr, p.1.min(r.1)),
        (sq, sr, q.1.min(r.1)),
    ] {
        let (a, m) = intersection_moments([s, t], h);
        area -= a;
        moment -= m;
    }
    let (a, m) = intersection_moments([sp, sq, sr], p.1.min(q.1).min(r.1));
    (area + a, moment + m)
}

/// Area and first moment of the intersection of the regions under the sets `s` (2 or 3 of them) clipped
/// at `h` (the least of their heights), exactly.
///
/// At height y < h the slice of the intersection is `[L(y), U(y)]`, L = max of the sets' `a + y·rise`, U =
/// min of their `d − y·fall`. Between the heights where two of those lines cross, L and U are linear in
/// y, so the slice length U − L is linear (integrated by the trapezoid rule, exactly) and the moment
/// density (U² − L²)/2 quadratic (Simpson's rule, exactly). U − L does not increase with y: the
/// intersection ends where it reaches 0.
#[inline]
fn intersection_moments<const K: usize>(s: [&OutputShape; K], h: f64) -> (f64, f64) {
    const { assert!(K == 2 || K == 3) };
    let ends = |y: f64| {
        let (mut l, mut u) = (
            s[0].corners[0] + y * s[0].rise,
            s[0].corners[3] - y * s[0].fall,
        );
        for t in &s[1..] {
            l = l.max(t.corners[0] + y * t.rise);
            u = u.min(t.corners[3] - y * t.fall);
        }
        (l, u)
    };
    let (mut l0, mut u0) = ends(0.0);
    if u0 <= l0 {
        return (0.0, 0.0);
    }
    // Heights in (0, h) where two of the L lines or two of the U lines cross, sorted, then h.
    let mut ys = [0.0f64; 7];
    let mut n = 0;
    for i in 0..K {
        for j in i + 1..K {
            let (p, q) = (s[i], s[j]);
            for y in [
                (q.corners[0] - p.corners[0]) / (p.rise - q.rise),
                (q.corners[3] - p.corners[3]) / (q.fall - p.fall),
            ] {
                // NaN and ±∞ (parallel lines) fail the test.
                if y > 0.0 && y < h {
                    let mut k = n;
                    while k > 0 && ys[k - 1] > y {
                        ys[k] = ys[k - 1];
                        k -= 1;
                    }
                    ys[k] = y;
                    n += 1;
                }
            }
        }
    }
    ys[n] = h;
    let (mut area, mut moment) = (0.0, 0.0);
    let mut y0 = 0.0;
    for &y in &ys[..=n] {
        let (mut l1, mut u1) = ends(y);
        let mut y1 = y;
        let empty = u1 <= l1;
        if empty {
            // The slice closes inside: where U − L, linear here, is 0.
            let t = (u0 - l0) / ((u0 - l0) - (u1 - l1));
            y1 = y0 + t * (y - y0);
            l1 = l0 + t * (l1 - l0);
            u1 = l1;
        }
        let dy = y1 - y0;
        let (lm, um) = (0.5 * (l0 + l1), 0.5 * (u0 + u1));
        area += 0.5 * dy * ((u0 - l0) + (u1 - l1));
        moment +=
            dy / 12.0 * ((u0 * u0 - l0 * l0) + 4.0 * (um * um - lm * lm) + (u1 * u1 - l1 * l1));
        if empty {
            break;
        }
        (y0, l0, u0) = (y1, l1, u1);
    }
    (area, moment)
}

/// Area and first moment of the upper envelope max_k min(h_k, μ_k(x)) of the clipped output sets
/// `pieces` = (set k, h_k), at most `P` of them (`E` = 4·`P`), exactly.
///
/// The corners of the clipped pieces, sorted, cut the axis into stretches on which every piece is one
/// straight line (or zero): which one follows from how many of the piece's corners lie at or left of the
/// stretch. On a stretch the envelope of those lines is convex. If one line is highest at both ends it is
/// the envelope; with two lines they cross once; otherwise the envelope is walked from the left: start
/// with the highest line (the steeper one on a tie); the next line to take over is, among the steeper
/// ones, the one that crosses the current line first. Each linear stretch of the envelope is integrated in
/// closed form (as in [`segment_moments`]).
fn envelope<const P: usize, const E: usize>(
    shapes: &[OutputShape],
    pieces: &[(u8, f64)],
) -> (f64, f64) {
    debug_assert!(E == 4 * P && pieces.len() <= P);
    let n = pieces.len().min(P);
    // Per piece: clipped corners, height, edge slopes; the events are the corners, sorted (insertion
    // sort on the way in; a piece's own corners come in order).
    let mut clipped = [[0.0f64; 4]; P];
    let mut height = [0.0f64; P];
    let mut rise = [0.0f64; P];
    let mut fall = [0.0f64; P];
    let mut events = [(0.0f64, 0u8); E];
    for (j, &(k, h)) in pieces[..n].iter().enumerate() {
        let s = &shapes[k as usize];
        clipped[j] = clipped_corners(&s.corners, h);
        height[j] = h;
        rise[j] = s.rise_slope;
        fall[j] = s.fall_slope;
        for (e, &x) in clipped[j].iter().enumerate() {
            let mut i = 4 * j + e;
            while i > 0 && events[i - 1].0 > x {
                events[i] = events[i - 1];
                i -= 1;
            }
            events[i] = (x, j as u8);
        }
    }
    let events = &events[..4 * n];

    // Σ w·(y0 + y1) and Σ w·(x0·(2·y0 + y1) + x1·(y0 + 2·y1)) over the envelope's linear pieces.
    let (mut sa, mut sm) = (0.0, 0.0);
    let mut add = |x0: f64, y0: f64, x1: f64, y1: f64| {
        let w = x1 - x0;
        sa += w * (y0 + y1);
        sm += w * (x0 * (2.0 * y0 + y1) + x1 * (y0 + 2.0 * y1));
    };
    // The line of each piece on the current stretch, y = level + slope·(x − at), and which are nonzero.
    let mut passed = [0u8; P];
    let mut line = [(0.0f64, 0.0f64, 0.0f64); P];
    let mut live = 0u32;
    let mut e = 0;
    while e < events.len() {
        let l = events[e].0;
        while let Some(&(x, j)) = events.get(e) {
            if x != l {
                break;
            }
            let j = j as usize;
            passed[j] += 1;
            let [a, _, _, d] = clipped[j];
            match passed[j] {
                1 => line[j] = (0.0, rise[j], a),
                2 => line[j] = (height[j], 0.0, 0.0),
                3 => line[j] = (0.0, -fall[j], d),
                _ => {}
            }
            if passed[j] < 4 {
                live |= 1 << j;
            } else {
                live &= !(1 << j);
            }
            e += 1;
        }
        let Some(&(r, _)) = events.get(e) else {
            break;
        };
        if live == 0 {
            continue;
        }
        // Values at both ends; the highest line at l (ties: the steeper) and at r (ties: the flatter).
        let mut ends = [(0.0f64, 0.0f64, 0.0f64); P]; // (y at l, y at r, slope)
        let mut n_live = 0;
        let (mut top_l, mut top_r) = (0, 0);
        let mut bits = live;
        while bits != 0 {
            let j = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let (level, slope, at) = line[j];
            let end = (level + slope * (l - at), level + slope * (r - at), slope);
            if n_live > 0 {
                let (tl, tr) = (ends[top_l], ends[top_r]);
                if end.0 > tl.0 || (end.0 == tl.0 && slope > tl.2) {
                    top_l = n_live;
                }
                if end.1 > tr.1 || (end.1 == tr.1 && slope < tr.2) {
                    top_r = n_live;
                }
            }
            ends[n_live] = end;
            n_live += 1;
        }
        let (yl, yr) = (ends[top_l].0, ends[top_r].1);
        if top_l == top_r {
            add(l, yl, r, yr);
            continue;
        }
        if n_live == 2 {
            // Line top_l is above at l, line top_r above at r: they cross once inside.
            let (dl, dr) = (ends[top_l].0 - ends[top_r].0, ends[top_l].1 - ends[top_r].1);
            let xc = l + (r - l) * (dl / (dl - dr));
            let yc = yl + ends[top_l].2 * (xc - l);
            add(l, yl, xc, yc);
            add(xc, yc, r, yr);
            continue;
        }
        let lines = &ends[..n_live];
        let width = r - l;
        let mut cur = top_l;
        let mut t = 0.0; // offset from l of the current position
        loop {
            let (yc, _, mc) = lines[cur];
            let mut next: Option<(usize, f64)> = None;
            for (j, &(y, _, m)) in lines.iter().enumerate() {
                if m <= mc {
                    continue;
                }
                // Where line j catches up with the current one.
                let tx = (yc - y) / (m - mc);
                if tx > t && tx < width {
                    let better = match next {
                        None => true,
                        Some((nj, nt)) => tx < nt || (tx == nt && m > lines[nj].2),
                    };
                    if better {
                        next = Some((j, tx));
                    }
                }
            }
            let t_end = next.map_or(width, |(_, tx)| tx);
            add(l + t, yc + mc * t, l + t_end, yc + mc * t_end);
            match next {
                Some((j, tx)) => {
                    cur = j;
                    t = tx;
                }
                None => break,
            }
        }
    }
    (0.5 * sa, sm / 6.0)
}

// ------------------------------------------------------------------------------------------------
// Reference implementation (tests only)

/// The general algorithm the fast path replaced, kept as a second method to test it against: every set's
/// membership, an odometer over the on sets, per-output strength over all sets, and an envelope sweep that
/// classifies every piece on every stretch by the stretch's midpoint.
#[cfg(test)]
impl FuzzySystem {
    fn infer_reference(&self, inputs: &[f64]) -> Outcome {
        let n = self.inputs.len();
        if inputs.len() != n {
            return Outcome::BadInput;
        }
        // Fuzzification: memberships of every set, and the sets that are "on" (μ > 0) per input.
        let mut mu = [[0.0f64; MAX_SETS]; MAX_INPUTS];
        let mut on = [[0u8; MAX_SETS]; MAX_INPUTS];
        let mut n_on = [0usize; MAX_INPUTS];
        for (i, (var, &x)) in self.inputs.iter().zip(inputs).enumerate() {
            if x.is_nan() {
                return Outcome::BadInput;
            }
            let x = var.clamp(x);
            for (k, set) in var.sets.iter().enumerate() {
                let m = set.membership(x);
                mu[i][k] = m;
                if m > 0.0 {
                    on[i][n_on[i]] = k as u8;
                    n_on[i] += 1;
                }
            }
            if n_on[i] == 0 {
                // Cannot happen: the sets cover the universe (checked at construction).
                return Outcome::NoRuleFired;
            }
        }

        let mut acc = Accumulator::new(self.aggregation);
        match &self.rules {
            Rules::Table { strides, cells } => {
                // Odometer over the combinations of "on" sets: only those rules can fire.
                let mut pos = [0usize; MAX_INPUTS];
                'combinations: loop {
                    let mut cell = 0usize;
                    let mut w = f64::INFINITY;
                    for i in 0..n {
                        let k = on[i][pos[i]] as usize;
                        cell += k * strides[i];
                        w = w.min(mu[i][k]);
                    }
                    if let Some(&out) = cells.get(cell) {
                        if out != 0 {
                            acc.fire(&self.output.sets[out as usize - 1].corners, out - 1, w);
                        }
                    }
                    let mut i = n;
                    loop {
                        if i == 0 {
                            break 'combinations;
                        }
                        i -= 1;
                        pos[i] += 1;
                        if pos[i] < n_on[i] {
                            break;
                        }
                        pos[i] = 0;
                    }
                }
            }
            Rules::List(list) => {
                for r in list {
                    let mut w = f64::INFINITY;
                    for (&k, m) in r.when[..n].iter().zip(&mu[..n]) {
                        if k != 0 {
                            w = w.min(m[k as usize - 1]);
                        }
                    }
                    if w > 0.0 {
                        acc.fire(&self.output.sets[r.then as usize].corners, r.then, w);
                    }
                }
            }
        }
        match acc.centroid(&self.output.sets) {
            Some(v) => Outcome::Value(v),
            None => Outcome::NoRuleFired,
        }
    }
}

/// Collects the fired rules: per output set the strongest firing (max), or running area and moment (sum).
#[cfg(test)]
struct Accumulator {
    aggregation: Aggregation,
    strength: [f64; MAX_SETS],
    area: f64,
    moment: f64,
}

#[cfg(test)]
impl Accumulator {
    fn new(aggregation: Aggregation) -> Self {
        Self {
            aggregation,
            strength: [0.0; MAX_SETS],
            area: 0.0,
            moment: 0.0,
        }
    }

    #[inline]
    fn fire(&mut self, corners: &[f64; 4], out: u8, w: f64) {
        if w <= 0.0 {
            return;
        }
        match self.aggregation {
            Aggregation::Max => {
                let s = &mut self.strength[out as usize];
                *s = s.max(w);
            }
            Aggregation::Sum => {
                let (a, m) = clipped_moments(corners, w);
                self.area += a;
                self.moment += m;
            }
        }
    }

    fn centroid(&self, sets: &[FuzzySet]) -> Option<f64> {
        let (area, moment) = match self.aggregation {
            Aggregation::Sum => (self.area, self.moment),
            Aggregation::Max => {
                let mut pieces = [([0.0f64; 4], 0.0f64); MAX_SETS];
                let mut n = 0;
                for (set, &h) in sets.iter().zip(&self.strength) {
                    if h > 0.0 {
                        pieces[n] = (set.corners, h);
                        n += 1;
                    }
                }
                envelope_moments(&pieces[..n])
            }
        };
        if area > 0.0 && area.is_finite() && moment.is_finite() {
            Some(moment / area)
        } else {
            None
        }
    }
}

/// Area and first moment of the upper envelope max_k min(h_k, μ_k(x)) of clipped trapezoids, exactly.
///
/// The corners of the clipped pieces cut the axis into stretches on which every piece is one straight line
/// (or zero). On each stretch the envelope of those lines is convex and is walked from the left: start
/// with the highest line (the steeper one on a tie); the next line to take over is, among the steeper
/// ones, the one that crosses the current line first. Each linear stretch of the envelope is integrated in
/// closed form ([`segment_moments`]).
#[cfg(test)]
fn envelope_moments(pieces: &[([f64; 4], f64)]) -> (f64, f64) {
    let mut clipped = [[0.0f64; 4]; MAX_SETS];
    let mut bp = [0.0f64; 4 * MAX_SETS];
    let mut n_bp = 0;
    for (j, (k, h)) in pieces.iter().enumerate() {
        clipped[j] = clipped_corners(k, *h);
        for &x in &clipped[j] {
            bp[n_bp] = x;
            n_bp += 1;
        }
    }
    let bp = &mut bp[..n_bp];
    bp.sort_unstable_by(f64::total_cmp);

    let mut area = 0.0;
    let mut moment = 0.0;
    // Lines on the current stretch: (value at its left end, slope).
    let mut lines = [(0.0f64, 0.0f64); MAX_SETS];
    for s in 1..bp.len() {
        let (l, r) = (bp[s - 1], bp[s]);
        if r <= l {
            continue;
        }
        let mid = 0.5 * (l + r);
        let mut n_lines = 0;
        for (j, (k, h)) in pieces.iter().enumerate() {
            let [a, b1, c1, d] = clipped[j];
            let line = if mid <= a || mid >= d {
                continue;
            } else if mid < b1 {
                let slope = 1.0 / (k[1] - k[0]);
                ((l - a) * slope, slope)
            } else if mid > c1 {
                let slope = -1.0 / (k[3] - k[2]);
                ((d - l) / (k[3] - k[2]), slope)
            } else {
                (*h, 0.0)
            };
            lines[n_lines] = line;
            n_lines += 1;
        }
        if n_lines == 0 {
            continue;
        }
        let lines = &lines[..n_lines];
        // The highest line at the left end (ties: the steepest, which stays highest to the right).
        let mut cur = 0;
        for (j, &(y, m)) in lines.iter().enumerate().skip(1) {
            let (yc, mc) = lines[cur];
            if y > yc || (y == yc && m > mc) {
                cur = j;
            }
        }
        let width = r - l;
        let mut t = 0.0; // offset from l of the current position
        loop {
            let (yc, mc) = lines[cur];
            let mut next: Option<(usize, f64)> = None;
            for (j, &(y, m)) in lines.iter().enumerate() {
                if m <= mc {
                    continue;
                }
                // Where line j catches up with the current one.
                let tx = (yc - y) / (m - mc);
                if tx > t && tx < width {
                    let better = match next {
                        None => true,
                        Some((nj, nt)) => tx < nt || (tx == nt && m > lines[nj].1),
                    };
                    if better {
                        next = Some((j, tx));
                    }
                }
            }
            let t_end = next.map_or(width, |(_, tx)| tx);
            let (da, dm) = segment_moments(l + t, yc + mc * t, l + t_end, yc + mc * t_end);
            area += da;
            moment += dm;
            match next {
                Some((j, tx)) => {
                    cur = j;
                    t = tx;
                }
                None => break,
            }
        }
    }
    (area, moment)
}

// ------------------------------------------------------------------------------------------------
// Checks

fn variable(raw: RawVariable, must_cover: bool) -> std::result::Result<Variable, Invalid> {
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

fn fuzzy_set(raw: RawFuzzySet, lo: f64, hi: f64) -> std::result::Result<FuzzySet, Invalid> {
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

fn rule_table(
    table: &RuleTable,
    inputs: &[Variable],
    n_out: usize,
) -> std::result::Result<(Rules, usize), Invalid> {
    let n = inputs.len();
    let mut strides = [0usize; MAX_INPUTS];
    let mut size = 1usize;
    for i in (0..n).rev() {
        strides[i] = size;
        size = size
            .checked_mul(inputs[i].sets.len())
            .filter(|&s| s <= MAX_RULE_CELLS)
            .ok_or_else(|| {
                Invalid::new(
                    "rules",
                    format!("the table would have more than {MAX_RULE_CELLS} cells"),
                )
            })?;
    }
    let mut cells = Vec::with_capacity(size);
    flatten_table(table, inputs, n_out, 0, "rules", &mut cells)?;
    let count = cells.iter().filter(|&&c| c != 0).count();
    if count == 0 {
        return Err(Invalid::new(
            "rules",
            "has no rule (every entry is 0 = no rule)",
        ));
    }
    Ok((Rules::Table { strides, cells }, count))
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

fn rule_list(
    list: &[RawRule],
    inputs: &[Variable],
    n_out: usize,
) -> std::result::Result<(Rules, usize), Invalid> {
    if list.is_empty() {
        return Err(Invalid::new("rule_list", "has no rule"));
    }
    let n = inputs.len();
    let mut rules = Vec::with_capacity(list.len());
    for (r, raw) in list.iter().enumerate() {
        let field = format!("rule_list[{r}]");
        if raw.when.len() != n {
            return Err(Invalid::new(
                join_field(&field, "when"),
                format!(
                    "must have one set index per input ({n}), got {}",
                    raw.when.len()
                ),
            ));
        }
        let mut when = [0u8; MAX_INPUTS];
        for (i, &k) in raw.when.iter().enumerate() {
            let m = inputs[i].sets.len();
            if k as usize > m {
                return Err(Invalid::new(
                    format!("{field}.when[{i}]"),
                    format!(
                        "must be a set index 1..={m} of input {i} `{}`, or 0 for any, got {k}",
                        inputs[i].name
                    ),
                ));
            }
            when[i] = k as u8;
        }
        if when.iter().all(|&k| k == 0) {
            return Err(Invalid::new(
                join_field(&field, "when"),
                "must name a set of at least one input",
            ));
        }
        if raw.then == 0 || raw.then as usize > n_out {
            return Err(Invalid::new(
                join_field(&field, "then"),
                format!("must be an output set index 1..={n_out}, got {}", raw.then),
            ));
        }
        rules.push(Rule {
            when,
            then: (raw.then - 1) as u8,
        });
    }
    Ok((Rules::List(rules), list.len()))
}

/// A YAML/serde error as [`Error::Data`]: serde_yaml prefixes nested errors with the dotted path
/// (`inputs[1].sets[0]: unknown field ...`); unknown and missing keys are appended to it.
fn yaml_error(file: &str, e: &serde_yaml::Error) -> Error {
    let text = e.to_string();
    let (mut field, message) = match text.split_once(": ") {
        Some((path, rest))
            if !path.is_empty()
                && path
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_.[]".contains(c)) =>
        {
            (path.to_string(), rest.to_string())
        }
        _ => (String::new(), text.clone()),
    };
    for marker in ["unknown field `", "missing field `"] {
        if let Some(rest) = message.strip_prefix(marker) {
            if let Some(key) = rest.split('`').next() {
                field = join_field(&field, key);
            }
        }
    }
    if field.is_empty() {
        field = "(document)".to_string();
    }
    Error::Data {
        file: file.to_string(),
        field,
        message,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // --------------------------------------------------------------------------------------------
    // Helpers

    fn set(shape: Shape, points: &[f64]) -> RawFuzzySet {
        RawFuzzySet {
            name: String::new(),
            shape,
            points: points.to_vec(),
        }
    }

    fn var(name: &str, lo: f64, hi: f64, sets: Vec<RawFuzzySet>) -> RawVariable {
        RawVariable {
            name: name.to_string(),
            description: String::new(),
            universe: [lo, hi],
            sets,
        }
    }

    fn table(rows: &[&[i64]]) -> RuleTable {
        RuleTable::Table(
            rows.iter()
                .map(|r| RuleTable::Table(r.iter().map(|&v| RuleTable::Cell(v)).collect()))
                .collect(),
        )
    }

    fn raw(inputs: Vec<RawVariable>, output: RawVariable, rules: RuleTable) -> RawFuzzySystem {
        RawFuzzySystem {
            version: 1,
            name: "test".to_string(),
            description: "test system".to_string(),
            source: None,
            licence: None,
            notes: Vec::new(),
            aggregation: Aggregation::Max,
            inputs,
            output,
            rules: Some(rules),
            rule_list: None,
        }
    }

    /// Two shoulders over [0, 1]: at x = 0.5 both have membership 0.5.
    fn two_shoulders(name: &str) -> RawVariable {
        var(
            name,
            0.0,
            1.0,
            vec![
                set(Shape::LeftShoulder, &[0.0, 1.0]),
                set(Shape::RightShoulder, &[0.0, 1.0]),
            ],
        )
    }

    /// Three sets over [0, 1]: left shoulder, triangle, right shoulder (a uniform partition).
    fn three_sets(name: &str) -> RawVariable {
        var(
            name,
            0.0,
            1.0,
            vec![
                set(Shape::LeftShoulder, &[0.0, 0.5]),
                set(Shape::Triangle, &[0.0, 0.5, 1.0]),
                set(Shape::RightShoulder, &[0.5, 1.0]),
            ],
        )
    }

    /// A system whose every rule implies the single output set `out`: the output is that set's centroid
    /// clipped at the premise value (0.5 at inputs (0.5, 0.5)).
    fn single_output_set(out: RawFuzzySet, lo: f64, hi: f64) -> FuzzySystem {
        FuzzySystem::new(raw(
            vec![two_shoulders("x"), two_shoulders("y")],
            var("u", lo, hi, vec![out]),
            table(&[&[1, 1], &[1, 1]]),
        ))
        .unwrap()
    }

    fn err(r: RawFuzzySystem) -> Invalid {
        FuzzySystem::new(r).expect_err("should be refused")
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    /// Tiny deterministic generator for property tests (xorshift64*).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.next()
        }
    }

    // --------------------------------------------------------------------------------------------
    // Independent implementation (scikit-fuzzy)

    const FIXTURES: [(&str, &str); 3] = [
        (
            "fuzzy_efficiency",
            include_str!("../../../tests/fixtures/fuzzy/fuzzy_efficiency.csv"),
        ),
        (
            "fuzzy_fuel",
            include_str!("../../../tests/fixtures/fuzzy/fuzzy_fuel.csv"),
        ),
        (
            "fuzzy_emissions",
            include_str!("../../../tests/fixtures/fuzzy/fuzzy_emissions.csv"),
        ),
    ];

    #[test]
    fn agrees_with_scikit_fuzzy_on_every_builtin() {
        assert_eq!(FIXTURES.len(), builtin_rule_bases().len());
        for (name, csv) in FIXTURES {
            let sys = FuzzySystem::builtin(name).unwrap();
            let [lo, hi] = sys.output().universe();
            let tol = 1e-3 * (hi - lo);
            let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
            let header = lines.next().unwrap();
            let names: Vec<&str> = sys.inputs().iter().map(|v| v.name()).collect();
            assert_eq!(header, format!("{},expected", names.join(",")), "{name}");
            let (mut rows, mut worst) = (0, 0.0f64);
            for line in lines {
                let v: Vec<f64> = line.split(',').map(|s| s.parse().unwrap()).collect();
                let ours = sys.eval2(v[0], v[1]);
                let diff = (ours - v[2]).abs();
                assert!(
                    diff <= tol,
                    "{name}: eval({}, {}) = {ours}, scikit-fuzzy {}",
                    v[0],
                    v[1],
                    v[2]
                );
                worst = worst.max(diff);
                rows += 1;
            }
            assert!(rows >= 200, "{name}: only {rows} fixture rows");
            eprintln!(
                "{name}: {rows} rows, max |rust - skfuzzy| = {worst:.3e} (tolerance {tol:.1e})"
            );
        }
    }

    // --------------------------------------------------------------------------------------------
    // Fast path against the reference implementation

    /// Absolute tolerance on the crisp output (output universes are O(10) wide).
    const FAST_TOL: f64 = 1e-12;

    /// |fast − reference| at `x`; both must agree on whether there is a value at all.
    fn fast_vs_reference(sys: &FuzzySystem, x: &[f64]) -> f64 {
        match (sys.infer(x), sys.infer_reference(x)) {
            (Outcome::Value(a), Outcome::Value(b)) => {
                let d = (a - b).abs();
                assert!(d <= FAST_TOL, "{x:?}: fast {a}, reference {b}");
                if x.len() == 2 {
                    assert_eq!(sys.eval2(x[0], x[1]).to_bits(), a.to_bits(), "eval2 {x:?}");
                }
                d
            }
            (Outcome::NoRuleFired, Outcome::NoRuleFired)
            | (Outcome::BadInput, Outcome::BadInput) => 0.0,
            _ => panic!("{x:?}: fast and reference disagree on whether a rule fired"),
        }
    }

    /// The neighbours of `x` one ulp away (x ≠ 0).
    fn ulp_neighbours(x: f64) -> [f64; 2] {
        let b = x.to_bits();
        [f64::from_bits(b - 1), f64::from_bits(b + 1)]
    }

    /// Probe values for one input: a grid (with every integer and half integer exactly on it), the
    /// universe edges and beyond, every set corner and its ulp neighbours.
    fn probes(v: &Variable, grid: usize) -> Vec<f64> {
        let [lo, hi] = v.universe();
        let w = hi - lo;
        let mut p: Vec<f64> = (0..=grid)
            .map(|i| lo - 0.05 * w + 1.1 * w * i as f64 / grid as f64)
            .collect();
        p.extend([lo, hi, f64::NEG_INFINITY, f64::INFINITY, lo - 1.0, hi + 1.0]);
        for s in v.sets() {
            for c in s.corners() {
                p.push(c);
                if c != 0.0 {
                    p.extend(ulp_neighbours(c));
                }
            }
        }
        p
    }

    #[test]
    fn fast_path_equals_reference_on_builtins() {
        for (name, text) in builtin_rule_bases() {
            for aggregation in [Aggregation::Max, Aggregation::Sum] {
                let mut raw: RawFuzzySystem = serde_yaml::from_str(text).unwrap();
                raw.aggregation = aggregation;
                let sys = FuzzySystem::new(raw).unwrap();
                // 220 steps over [0.5, 11.5]: every integer (set corner) and half integer exactly.
                let grid: Vec<f64> = (0..=220).map(|i| (10 + i) as f64 / 20.0).collect();
                let (p0, p1) = (probes(&sys.inputs()[0], 0), probes(&sys.inputs()[1], 0));
                let (mut worst, mut count) = (0.0f64, 0);
                for (xs, ys) in [(&grid, &grid), (&p0, &p1), (&grid, &p1), (&p0, &grid)] {
                    for &x in xs.iter() {
                        for &y in ys.iter() {
                            worst = worst.max(fast_vs_reference(&sys, &[x, y]));
                            count += 1;
                        }
                    }
                }
                let mut rng = Rng(0xfa57_0000 + count as u64);
                for _ in 0..20_000 {
                    let x = [rng.range(0.5, 11.5), rng.range(0.5, 11.5)];
                    worst = worst.max(fast_vs_reference(&sys, &x));
                    count += 1;
                }
                assert!(sys.eval2(f64::NAN, 3.0).is_nan() && sys.eval2(3.0, f64::NAN).is_nan());
                eprintln!("{name} ({aggregation:?}): {count} points, max |fast - reference| = {worst:.2e}");
            }
        }
    }

    /// A random input variable over [lo, hi] whose sets cover it: set k spans (p_{k-1}, p_{k+1}) of a
    /// random partition (the first and last with a vertical outer edge), with random tops, vertical edges
    /// and triangles, plus `extra` random trapezoids anywhere.
    fn random_input(rng: &mut Rng, name: &str, n_sets: usize, extra: usize) -> RawVariable {
        let (lo, hi) = (rng.range(-5.0, 5.0), 0.0);
        let hi = lo + rng.range(0.5, 20.0) + hi;
        let mut p: Vec<f64> = (0..n_sets).map(|_| rng.range(lo, hi)).collect();
        p.push(lo);
        p.push(hi);
        p.sort_by(f64::total_cmp);
        p.dedup();
        let mut sets = Vec::new();
        for k in 1..p.len() - 1 {
            let (a, d) = (p[k - 1], p[k + 1]);
            let mut bc = [rng.range(a, d), rng.range(a, d)];
            bc.sort_by(f64::total_cmp);
            let [mut b, mut c] = bc;
            match (rng.next() * 5.0) as u32 {
                0 => b = a,
                1 => c = d,
                2 => c = b,
                _ => {}
            }
            if k == 1 {
                b = a;
            }
            if k == p.len() - 2 {
                c = d;
            }
            sets.push(if b == c {
                set(Shape::Triangle, &[a, b, d])
            } else {
                set(Shape::Trapezoid, &[a, b, c, d])
            });
        }
        for _ in 0..extra {
            let mut k = [0.0; 4];
            for v in &mut k {
                *v = rng.range(lo, hi);
            }
            k.sort_by(f64::total_cmp);
            sets.push(set(Shape::Trapezoid, &k));
        }
        var(name, lo, hi, sets)
    }

    /// Random output sets: trapezoids, triangles, vertical edges, shoulders, over [0, 10].
    fn random_output(rng: &mut Rng, n_sets: usize) -> RawVariable {
        let sets = (0..n_sets)
            .map(|_| {
                let mut k = [0.0; 4];
                for v in &mut k {
                    *v = (rng.range(0.0, 10.0) * 8.0).round() / 8.0; // shared corners are likely
                }
                k.sort_by(f64::total_cmp);
                if k[3] == k[0] {
                    k[3] = k[0] + 0.5;
                }
                match (rng.next() * 6.0) as u32 {
                    0 => set(Shape::Triangle, &[k[0], k[1], k[3]]),
                    1 => set(Shape::LeftShoulder, &[k[2], k[3]]),
                    2 => set(Shape::RightShoulder, &[k[0], k[1]]),
                    3 => set(Shape::Trapezoid, &[k[0], k[0], k[3], k[3]]),
                    _ => set(Shape::Trapezoid, &k),
                }
            })
            .collect();
        var("u", 0.0, 10.5, sets)
    }

    fn random_table(rng: &mut Rng, dims: &[usize], n_out: usize, zeros: f64) -> RuleTable {
        match dims.split_first() {
            None => RuleTable::Cell(if rng.next() < zeros {
                0
            } else {
                1 + (rng.next() * n_out as f64) as i64
            }),
            Some((&d, rest)) => RuleTable::Table(
                (0..d)
                    .map(|_| random_table(rng, rest, n_out, zeros))
                    .collect(),
            ),
        }
    }

    #[test]
    fn fast_path_equals_reference_on_random_systems() {
        let mut rng = Rng(0x0dd_5eed);
        let (mut worst, mut count, mut systems) = (0.0f64, 0, 0);
        let mut max_fired = 0;
        let mut few = [0usize; 2]; // systems with the large / the small fired-set buffers
        for case in 0..300 {
            let n_in = 2 + case % 3;
            let inputs: Vec<RawVariable> = (0..n_in)
                .map(|i| {
                    let n = 1 + (rng.next() * 6.0) as usize;
                    let extra = (rng.next() * 3.0) as usize;
                    random_input(&mut rng, &format!("x{i}"), n, extra)
                })
                .collect();
            let n_out = 1 + (rng.next() * 12.0) as usize;
            let output = random_output(&mut rng, n_out);
            let dims: Vec<usize> = inputs.iter().map(|v| v.sets.len()).collect();
            let zeros = [0.0, 0.2, 0.7][case % 3];
            let mut r = raw(inputs, output, random_table(&mut rng, &dims, n_out, zeros));
            if case % 4 == 3 {
                // The same premises as a rule list, plus wildcard rules.
                let table = r.rules.take().unwrap();
                let mut list = Vec::new();
                let mut cells = Vec::new();
                fn flat(t: &RuleTable, out: &mut Vec<i64>) {
                    match t {
                        RuleTable::Cell(v) => out.push(*v),
                        RuleTable::Table(rows) => rows.iter().for_each(|t| flat(t, out)),
                    }
                }
                flat(&table, &mut cells);
                for (c, &v) in cells.iter().enumerate() {
                    if v == 0 {
                        continue;
                    }
                    let mut when = vec![0u32; n_in];
                    let mut rest = c;
                    for i in (0..n_in).rev() {
                        when[i] = (rest % dims[i]) as u32 + 1;
                        rest /= dims[i];
                    }
                    list.push(RawRule {
                        when,
                        then: v as u32,
                    });
                }
                for _ in 0..3 {
                    let mut when: Vec<u32> = dims
                        .iter()
                        .map(|&d| (rng.next() * (d + 1) as f64) as u32)
                        .collect();
                    when[0] = when[0].max(1);
                    list.push(RawRule {
                        when,
                        then: 1 + (rng.next() * n_out as f64) as u32,
                    });
                }
                r.rule_list = Some(list);
            }
            if case % 2 == 1 {
                r.aggregation = Aggregation::Sum;
            }
            let Ok(sys) = FuzzySystem::new(r) else {
                continue; // e.g. an all-zero table
            };
            systems += 1;
            few[sys.few_fired as usize] += 1;
            let probe: Vec<Vec<f64>> = sys.inputs().iter().map(|v| probes(v, 12)).collect();
            for _ in 0..400 {
                // Mostly corners and grid points (exact breakpoints), some uniform.
                let x: Vec<f64> = probe
                    .iter()
                    .zip(sys.inputs())
                    .map(|(p, v)| {
                        if rng.next() < 0.7 {
                            p[(rng.next() * p.len() as f64) as usize]
                        } else {
                            let [lo, hi] = v.universe();
                            rng.range(lo, hi)
                        }
                    })
                    .collect();
                max_fired = max_fired.max(distinct_fired(&sys, &x));
                worst = worst.max(fast_vs_reference(&sys, &x));
                count += 1;
            }
        }
        assert!(systems >= 200, "only {systems} systems built");
        assert!(few[0] > 20 && few[1] > 20, "buffer sizes used: {few:?}");
        assert!(
            max_fired > 4,
            "the envelope for more than 4 pieces was not exercised"
        );
        eprintln!(
            "{systems} random systems, {count} points, up to {max_fired} output sets fired, \
             max |fast - reference| = {worst:.2e}"
        );
    }

    /// How many distinct output sets fire at `x` (reference fuzzification).
    fn distinct_fired(sys: &FuzzySystem, x: &[f64]) -> usize {
        let mut seen = [false; MAX_SETS];
        let n = sys.inputs().len();
        let mu =
            |i: usize, k: usize| sys.inputs()[i].sets()[k].membership(sys.inputs()[i].clamp(x[i]));
        match &sys.rules {
            Rules::Table { strides, cells } => {
                for (c, &out) in cells.iter().enumerate() {
                    if out == 0 {
                        continue;
                    }
                    let mut rest = c;
                    let mut w = f64::INFINITY;
                    for (i, &stride) in strides[..n].iter().enumerate() {
                        w = w.min(mu(i, rest / stride));
                        rest %= stride;
                    }
                    if w > 0.0 {
                        seen[out as usize - 1] = true;
                    }
                }
            }
            Rules::List(list) => {
                for r in list {
                    let w = (0..n)
                        .filter(|&i| r.when[i] != 0)
                        .map(|i| mu(i, r.when[i] as usize - 1))
                        .fold(f64::INFINITY, f64::min);
                    if w > 0.0 {
                        seen[r.then as usize] = true;
                    }
                }
            }
        }
        seen.iter().filter(|&&s| s).count()
    }

    #[test]
    fn fast_envelope_equals_reference_envelope() {
        let mut rng = Rng(0x0e7e_109e);
        let mut worst = 0.0f64;
        for case in 0..2000 {
            let n = [2, 3, 4, 1 + case % 12][case % 4];
            let out = random_output(&mut rng, n);
            let shapes: Vec<OutputShape> = out
                .sets
                .into_iter()
                .map(|s| OutputShape::new(&fuzzy_set(s, 0.0, 10.5).unwrap()))
                .collect();
            let mut fired = Vec::new();
            let mut pieces = Vec::new();
            for (k, s) in shapes.iter().enumerate() {
                if rng.next() < 0.8 {
                    let h = if rng.next() < 0.2 {
                        1.0
                    } else {
                        rng.range(1e-3, 1.0)
                    };
                    fired.push((k as u8, h));
                    pieces.push((s.corners, h));
                }
            }
            if pieces.is_empty() {
                continue;
            }
            let (ra, rm) = envelope_moments(&pieces);
            let sweep = if pieces.len() <= FEW {
                envelope::<FEW, { 4 * FEW }>(&shapes, &fired)
            } else {
                envelope::<MAX_SETS, { 4 * MAX_SETS }>(&shapes, &fired)
            };
            let tables = PairTables::new(&shapes);
            assert!(tables.is_some());
            let (union, tabulated) = match fired[..] {
                [p, q] => (
                    Some(union2(&shapes, None, p, q)),
                    Some(union2(&shapes, tables.as_ref(), p, q)),
                ),
                [p, q, r] => (Some(union3(&shapes, p, q, r)), None),
                _ => (None, None),
            };
            for (method, (fa, fm)) in [
                ("sweep", Some(sweep)),
                ("union", union),
                ("tabulated", tabulated),
            ]
            .into_iter()
            .filter_map(|(m, v)| v.map(|v| (m, v)))
            {
                assert!(
                    close(fa, ra, 1e-12 * ra.max(1.0)),
                    "case {case} {method}: area {fa} vs {ra}"
                );
                let d = (fm / fa - rm / ra).abs();
                assert!(
                    d <= FAST_TOL,
                    "case {case} {method}: centroid {} vs {}",
                    fm / fa,
                    rm / ra
                );
                worst = worst.max(d);
            }
        }
        eprintln!("max |fast - reference| envelope centroid = {worst:.2e}");
    }

    // --------------------------------------------------------------------------------------------
    // Hand-computed cases

    #[test]
    fn triangle_clipped_at_half_has_hand_centroid() {
        // Triangle [0, 1, 4] clipped at 0.5: rise 0..0.5, top 0.5..2.5, fall 2.5..4. Area 1.5,
        // moment 1/24 + 3/2 + 9/8 = 8/3, centroid 16/9.
        let sys = single_output_set(set(Shape::Triangle, &[0.0, 1.0, 4.0]), 0.0, 4.0);
        assert!(close(sys.eval2(0.5, 0.5), 16.0 / 9.0, 1e-14));
        // Fully fired (inputs at a corner of the input space): the triangle's centroid (0+1+4)/3.
        assert!(close(sys.eval2(0.0, 1.0), 5.0 / 3.0, 1e-14));
        // Sum aggregation of four rules implying the same set: the same centroid.
        let mut r = raw(
            vec![two_shoulders("x"), two_shoulders("y")],
            var("u", 0.0, 4.0, vec![set(Shape::Triangle, &[0.0, 1.0, 4.0])]),
            table(&[&[1, 1], &[1, 1]]),
        );
        r.aggregation = Aggregation::Sum;
        let sum = FuzzySystem::new(r).unwrap();
        assert!(close(sum.eval2(0.5, 0.5), 16.0 / 9.0, 1e-14));
    }

    #[test]
    fn overlapping_sets_envelope_has_hand_centroid() {
        let a = [0.0, 1.0, 1.0, 2.0];
        let b = [1.0, 2.0, 2.0, 3.0];
        // Both fully fired: symmetric about 1.5, area 2 - 1/4 (the overlap under both).
        let (area, m) = envelope_moments(&[(a, 1.0), (b, 1.0)]);
        assert!(close(area, 1.75, 1e-14) && close(m / area, 1.5, 1e-14));
        // B clipped at 0.5: pieces meet at (1.5, 0.5); area 3/2, moment 17/8, centroid 17/12.
        let (area, m) = envelope_moments(&[(a, 1.0), (b, 0.5)]);
        assert!(close(area, 1.5, 1e-14), "{area}");
        assert!(close(m / area, 17.0 / 12.0, 1e-14), "{}", m / area);
        // B clipped at 0.8: its rise crosses A's fall at x = 1.5, not a corner of either piece.
        // Envelope = A + B - min(A, B), min(A, B) the triangle 1..2 of height 0.5 (area 1/4, centroid 1.5).
        let (area, m) = envelope_moments(&[(a, 1.0), (b, 0.8)]);
        let (ab, mb) = clipped_moments(&b, 0.8);
        let want_area = 1.0 + ab - 0.25;
        let want_m = 1.0 + mb - 0.25 * 1.5;
        assert!(close(area, want_area, 1e-14) && close(m, want_m, 1e-14));
        // Vertical edges: a rectangle [0, 0, 1, 1] and a right triangle [0, 0, 0, 3].
        let (area, m) = envelope_moments(&[([0.0, 0.0, 1.0, 1.0], 1.0)]);
        assert!(close(area, 1.0, 1e-15) && close(m / area, 0.5, 1e-15));
        let (area, m) = envelope_moments(&[([0.0, 0.0, 0.0, 3.0], 1.0)]);
        assert!(close(area, 1.5, 1e-15) && close(m / area, 1.0, 1e-15));
    }

    #[test]
    fn envelope_matches_dense_quadrature() {
        let mut rng = Rng(0x5eed_f00d);
        for case in 0..100 {
            let n = 1 + (rng.next() * 6.0) as usize;
            let pieces: Vec<([f64; 4], f64)> = (0..n)
                .map(|_| {
                    let mut k = [0.0; 4];
                    for v in &mut k {
                        *v = rng.range(0.0, 10.0);
                    }
                    k.sort_by(f64::total_cmp);
                    // Keep the edges sloped so the trapezoid rule below converges at O(h^2).
                    k[1] = k[1].max(k[0] + 0.05);
                    k[2] = k[2].max(k[1]);
                    k[3] = k[3].max(k[2] + 0.05);
                    (k, rng.range(0.05, 1.0))
                })
                .collect();
            let (area, m) = envelope_moments(&pieces);
            let env = |x: f64| {
                pieces
                    .iter()
                    .map(|(k, h)| membership(k, x).min(*h))
                    .fold(0.0, f64::max)
            };
            let (lo, hi) = (0.0, 11.0);
            let steps = 200_000;
            let dx = (hi - lo) / steps as f64;
            let (mut qa, mut qm) = (0.0, 0.0);
            for s in 0..steps {
                let (x0, x1) = (lo + s as f64 * dx, lo + (s + 1) as f64 * dx);
                let (y0, y1) = (env(x0), env(x1));
                qa += 0.5 * dx * (y0 + y1);
                qm += 0.5 * dx * (x0 * y0 + x1 * y1);
            }
            assert!(close(area, qa, 1e-6), "case {case}: area {area} vs {qa}");
            assert!(
                close(m / area, qm / qa, 1e-6),
                "case {case}: centroid {} vs {}",
                m / area,
                qm / qa
            );
        }
    }

    #[test]
    fn symmetric_system_gives_the_midpoint() {
        // Output sets symmetric about 0.5 and a table with rules[2-i][2-j] = 4 - rules[i][j]:
        // u(1 - x, 1 - y) = 1 - u(x, y); the table is also symmetric, so u(x, 1 - x) = 0.5.
        let sys = FuzzySystem::new(raw(
            vec![three_sets("x"), three_sets("y")],
            var(
                "u",
                0.0,
                1.0,
                vec![
                    set(Shape::Triangle, &[0.0, 0.2, 0.4]),
                    set(Shape::Triangle, &[0.3, 0.5, 0.7]),
                    set(Shape::Triangle, &[0.6, 0.8, 1.0]),
                ],
            ),
            table(&[&[1, 1, 2], &[1, 2, 3], &[2, 3, 3]]),
        ))
        .unwrap();
        assert!(close(sys.eval2(0.5, 0.5), 0.5, 1e-15));
        let mut rng = Rng(42);
        for _ in 0..500 {
            let (x, y) = (rng.next(), rng.next());
            assert!(close(sys.eval2(x, 1.0 - x), 0.5, 1e-12), "x = {x}");
            let s = sys.eval2(x, y) + sys.eval2(1.0 - x, 1.0 - y);
            assert!(close(s, 1.0, 1e-12), "({x}, {y}): {s}");
        }
        // Fully fired single rules give the set centres.
        assert!(close(sys.eval2(0.0, 0.0), 0.2, 1e-15));
        assert!(close(sys.eval2(1.0, 1.0), 0.8, 1e-15));
    }

    #[test]
    fn shoulders_saturate_and_inputs_are_clamped() {
        let v = variable(three_sets("x"), true).unwrap();
        let [l, t, r] = [&v.sets()[0], &v.sets()[1], &v.sets()[2]];
        assert_eq!(l.corners(), [0.0, 0.0, 0.0, 0.5]);
        assert_eq!(r.corners(), [0.5, 1.0, 1.0, 1.0]);
        assert_eq!(
            (l.membership(0.0), l.membership(0.25), l.membership(0.5)),
            (1.0, 0.5, 0.0)
        );
        assert_eq!(
            (r.membership(0.5), r.membership(0.75), r.membership(1.0)),
            (0.0, 0.5, 1.0)
        );
        assert_eq!(
            (t.membership(0.0), t.membership(0.5), t.membership(1.0)),
            (0.0, 1.0, 0.0)
        );
        // A trapezoid shoulder with a flat top inside the universe.
        let wide = fuzzy_set(set(Shape::LeftShoulder, &[2.0, 3.0]), 0.0, 10.0).unwrap();
        assert_eq!(wide.corners(), [0.0, 0.0, 2.0, 3.0]);
        assert_eq!((wide.membership(1.0), wide.membership(2.5)), (1.0, 0.5));

        // Output left shoulder [1, 2] over [0, 4] fully fired: area 1.5, moment 7/6, centroid 7/9.
        let sys = single_output_set(set(Shape::LeftShoulder, &[1.0, 2.0]), 0.0, 4.0);
        assert!(close(sys.eval2(0.0, 0.0), 7.0 / 9.0, 1e-14));
        // Right shoulder [2, 3] over [0, 4]: mirror image, centroid 4 - 7/9.
        let sys = single_output_set(set(Shape::RightShoulder, &[2.0, 3.0]), 0.0, 4.0);
        assert!(close(sys.eval2(1.0, 1.0), 4.0 - 7.0 / 9.0, 1e-14));

        // Outside the universe = at its edge.
        let sys = FuzzySystem::builtin("fuzzy_efficiency").unwrap();
        assert_eq!(sys.eval2(-3.0, 25.0), sys.eval2(1.0, 11.0));
        assert_eq!(
            sys.eval2(f64::INFINITY, f64::NEG_INFINITY),
            sys.eval2(11.0, 1.0)
        );
        assert_eq!(sys.eval(&[0.5, 11.5]), sys.eval(&[1.0, 11.0]));
    }

    #[test]
    fn single_fully_fired_rule_gives_the_set_centre() {
        // At lattice points of the ADVISOR rule bases exactly one rule fires, at strength 1, and the output
        // is the centre of its (symmetric triangular) output set.
        for (name, text) in builtin_rule_bases() {
            let sys = FuzzySystem::builtin(name).unwrap();
            let raw: RawFuzzySystem = serde_yaml::from_str(text).unwrap();
            let RuleTable::Table(rows) = raw.rules.unwrap() else {
                panic!("{name}: not a table")
            };
            for (i, row) in rows.iter().enumerate() {
                let RuleTable::Table(row) = row else { panic!() };
                for (j, cell) in row.iter().enumerate() {
                    let RuleTable::Cell(k) = cell else { panic!() };
                    let c = sys.output().sets()[*k as usize - 1].corners();
                    let u = sys.eval2(1.0 + i as f64, 1.0 + j as f64);
                    assert!(
                        close(u, c[1], 1e-13),
                        "{name} rules[{i}][{j}]: {u} vs {}",
                        c[1]
                    );
                }
            }
        }
    }

    /// ADVISOR's mfuzzy_*.m, ported line by line (membership from [min, max], rule_valid, premise = min,
    /// area = width*(p - p^2/2), u = sum(centre*area)/sum(area)).
    fn advisor_mfuzzy(rule: &[Vec<usize>], ice: &[[f64; 2]], torque: f64, soc: f64) -> f64 {
        let n = rule.len();
        let mf = |k: usize| -> [f64; 2] {
            // mf_soc_min/max = mf_torque_min/max: [1,2], [1,3], [2,4], ..., [9,11], [10,11].
            if k == 0 {
                [1.0, 2.0]
            } else if k == n - 1 {
                [n as f64 - 1.0, n as f64]
            } else {
                [k as f64, k as f64 + 2.0]
            }
        };
        let fuzzify = |x: f64| -> Vec<(bool, f64)> {
            (0..n)
                .map(|i| {
                    let [lo, hi] = mf(i);
                    let (c, w) = ((lo + hi) / 2.0, (lo - hi).abs());
                    if i == 0 {
                        if x < hi {
                            (
                                true,
                                if x <= lo {
                                    1.0
                                } else {
                                    (1.0 + (lo - x) / w).max(0.0)
                                },
                            )
                        } else {
                            (false, 0.0)
                        }
                    } else if i == n - 1 {
                        if x > lo {
                            (
                                true,
                                if x <= hi {
                                    (1.0 + (x - hi) / w).max(0.0)
                                } else {
                                    1.0
                                },
                            )
                        } else {
                            (false, 0.0)
                        }
                    } else if x < hi && x > lo {
                        let v = if x <= c {
                            1.0 + (x - c) / (0.5 * w)
                        } else {
                            1.0 + (c - x) / (0.5 * w)
                        };
                        (true, v.max(0.0))
                    } else {
                        (false, 0.0)
                    }
                })
                .collect()
        };
        let (ms, mt) = (fuzzify(soc), fuzzify(torque));
        let (mut cog1, mut cog2) = (0.0, 0.0);
        for i in 0..n {
            for j in 0..n {
                if ms[j].0 && mt[i].0 {
                    let p = ms[j].1.min(mt[i].1);
                    let [lo, hi] = ice[rule[i][j] - 1];
                    let centre = (hi + lo) / 2.0;
                    let area = ((hi - lo) * (p - p * p / 2.0)).abs();
                    cog1 += centre * area;
                    cog2 += area;
                }
            }
        }
        cog1 / cog2
    }

    #[test]
    fn sum_aggregation_reproduces_advisor_mfuzzy() {
        let mut rng = Rng(2001);
        for (name, text) in builtin_rule_bases() {
            let mut raw: RawFuzzySystem = serde_yaml::from_str(text).unwrap();
            raw.aggregation = Aggregation::Sum;
            let RuleTable::Table(rows) = raw.rules.clone().unwrap() else {
                panic!()
            };
            let rule: Vec<Vec<usize>> = rows
                .iter()
                .map(|r| match r {
                    RuleTable::Table(c) => c
                        .iter()
                        .map(|v| match v {
                            RuleTable::Cell(k) => *k as usize,
                            RuleTable::Table(_) => panic!(),
                        })
                        .collect(),
                    RuleTable::Cell(_) => panic!(),
                })
                .collect();
            let ice: Vec<[f64; 2]> = raw
                .output
                .sets
                .iter()
                .map(|s| [s.points[0], s.points[2]])
                .collect();
            let sys = FuzzySystem::new(raw).unwrap();
            for _ in 0..2000 {
                let (t, s) = (rng.range(1.0, 11.0), rng.range(1.0, 11.0));
                let want = advisor_mfuzzy(&rule, &ice, t, s);
                let got = sys.eval2(t, s);
                assert!(
                    close(got, want, 1e-12),
                    "{name} ({t}, {s}): {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn rule_list_equals_table() {
        let text = builtin_rule_base("FUZZY_FUEL").unwrap();
        let table_sys = FuzzySystem::from_yaml(text, "fuzzy_fuel").unwrap();
        let mut raw: RawFuzzySystem = serde_yaml::from_str(text).unwrap();
        let RuleTable::Table(rows) = raw.rules.take().unwrap() else {
            panic!()
        };
        let mut list = Vec::new();
        for (i, row) in rows.iter().enumerate() {
            let RuleTable::Table(row) = row else { panic!() };
            for (j, cell) in row.iter().enumerate() {
                let RuleTable::Cell(k) = cell else { panic!() };
                list.push(RawRule {
                    when: vec![i as u32 + 1, j as u32 + 1],
                    then: *k as u32,
                });
            }
        }
        raw.rule_list = Some(list);
        let list_sys = FuzzySystem::new(raw).unwrap();
        assert_eq!(list_sys.rule_count(), 121);
        assert_eq!(table_sys.rule_count(), 121);
        let mut rng = Rng(7);
        for _ in 0..1000 {
            let (x, y) = (rng.range(0.0, 12.0), rng.range(0.0, 12.0));
            assert!(close(table_sys.eval2(x, y), list_sys.eval2(x, y), 1e-13));
        }
    }

    #[test]
    fn three_inputs_and_wildcards() {
        let out = var(
            "u",
            0.0,
            1.0,
            vec![
                set(Shape::Triangle, &[0.0, 0.0, 0.5]),
                set(Shape::Triangle, &[0.5, 1.0, 1.0]),
            ],
        );
        // u is high iff at least two of the three inputs are high.
        let t = |v: [[i64; 2]; 2]| RuleTable::Table(v.iter().map(table_row).collect());
        fn table_row(r: &[i64; 2]) -> RuleTable {
            RuleTable::Table(r.iter().map(|&v| RuleTable::Cell(v)).collect())
        }
        let rules = RuleTable::Table(vec![t([[1, 1], [1, 2]]), t([[1, 2], [2, 2]])]);
        let mut r = raw(
            vec![two_shoulders("a"), two_shoulders("b"), two_shoulders("c")],
            out,
            rules,
        );
        let sys = FuzzySystem::new(r.clone()).unwrap();
        // One fully fired rule: centroid of the implied right triangle [0.5, 1, 1] is 5/6.
        assert!(close(sys.eval(&[1.0, 1.0, 0.0]), 5.0 / 6.0, 1e-14));
        assert!(close(sys.eval(&[0.0, 1.0, 0.0]), 1.0 / 6.0, 1e-14));
        assert!(sys.eval(&[1.0, 1.0]).is_nan(), "wrong number of inputs");
        assert!(sys.eval2(1.0, 1.0).is_nan());
        // The same idea as a rule list with wildcards: any two inputs high -> high, any two low -> low
        // (not the same system: a wildcard drops the third input from the premise).
        r.rules = None;
        r.rule_list = Some(vec![
            RawRule {
                when: vec![2, 2, 0],
                then: 2,
            },
            RawRule {
                when: vec![2, 0, 2],
                then: 2,
            },
            RawRule {
                when: vec![0, 2, 2],
                then: 2,
            },
            RawRule {
                when: vec![1, 1, 0],
                then: 1,
            },
            RawRule {
                when: vec![1, 0, 1],
                then: 1,
            },
            RawRule {
                when: vec![0, 1, 1],
                then: 1,
            },
        ]);
        let list = FuzzySystem::new(r).unwrap();
        let lo_set = [0.0, 0.0, 0.0, 0.5];
        let hi_set = [0.5, 1.0, 1.0, 1.0];
        let expect = |low: f64, high: f64| {
            let (area, m) = envelope_moments(&[(lo_set, low), (hi_set, high)]);
            m / area
        };
        let mut rng = Rng(3);
        for _ in 0..300 {
            let x = [rng.next(), rng.next(), rng.next()];
            // Shoulders over [0, 1]: μ_high = x, μ_low = 1 - x.
            let (h, l) = (x, x.map(|v| 1.0 - v));
            // Table: max over the 8 cells of the min of the three memberships.
            let (mut t_low, mut t_high) = (0.0f64, 0.0f64);
            for cell in 0..8 {
                let bits = [cell & 4 != 0, cell & 2 != 0, cell & 1 != 0];
                let w = (0..3)
                    .map(|i| if bits[i] { h[i] } else { l[i] })
                    .fold(f64::INFINITY, f64::min);
                if bits.iter().filter(|&&b| b).count() >= 2 {
                    t_high = t_high.max(w);
                } else {
                    t_low = t_low.max(w);
                }
            }
            assert!(close(sys.eval(&x), expect(t_low, t_high), 1e-13), "{x:?}");
            // List with wildcards: max over the pairs of inputs.
            let pairs = [(0, 1), (0, 2), (1, 2)];
            let l_high = pairs
                .iter()
                .map(|&(i, j)| h[i].min(h[j]))
                .fold(0.0, f64::max);
            let l_low = pairs
                .iter()
                .map(|&(i, j)| l[i].min(l[j]))
                .fold(0.0, f64::max);
            assert!(close(list.eval(&x), expect(l_low, l_high), 1e-13), "{x:?}");
        }
    }

    #[test]
    fn no_rule_fired_and_bad_inputs() {
        // Rules only for (low, low): at (1, 1) nothing fires.
        let sys = FuzzySystem::new(raw(
            vec![two_shoulders("x"), two_shoulders("y")],
            var("u", 2.0, 6.0, vec![set(Shape::Triangle, &[2.0, 3.0, 4.0])]),
            table(&[&[1, 0], &[0, 0]]),
        ))
        .unwrap();
        assert_eq!(sys.rule_count(), 1);
        assert_eq!(sys.try_eval(&[1.0, 1.0]), None);
        assert_eq!(
            sys.eval(&[1.0, 1.0]),
            4.0,
            "midpoint of the output universe"
        );
        assert!(close(sys.eval(&[0.0, 0.0]), 3.0, 1e-15));
        assert!(sys.eval(&[f64::NAN, 0.0]).is_nan());
        assert_eq!(sys.try_eval(&[f64::NAN, 0.0]), None);
        assert!(sys.eval(&[0.0]).is_nan());
        assert!(sys.eval(&[0.0, 0.0, 0.0]).is_nan());
    }

    // --------------------------------------------------------------------------------------------
    // Refusals

    fn good() -> RawFuzzySystem {
        raw(
            vec![three_sets("x"), three_sets("y")],
            var(
                "u",
                0.0,
                1.0,
                vec![
                    set(Shape::Triangle, &[0.0, 0.2, 0.4]),
                    set(Shape::Triangle, &[0.3, 0.5, 0.7]),
                    set(Shape::Triangle, &[0.6, 0.8, 1.0]),
                ],
            ),
            table(&[&[1, 1, 2], &[1, 2, 3], &[2, 3, 3]]),
        )
    }

    #[test]
    fn refuses_set_index_out_of_range() {
        assert!(FuzzySystem::new(good()).is_ok());
        let mut r = good();
        r.rules = Some(table(&[&[1, 1, 2], &[1, 2, 4], &[2, 3, 3]]));
        let e = err(r);
        assert_eq!(e.field, "rules[1][2]");
        assert!(
            e.message.contains("1..=3") && e.message.contains("got 4"),
            "{e}"
        );
        let mut r = good();
        r.rules = Some(table(&[&[1, 1, 2], &[1, 2, 3], &[-1, 3, 3]]));
        assert_eq!(err(r).field, "rules[2][0]");
        let mut r = good();
        r.rules = None;
        r.rule_list = Some(vec![RawRule {
            when: vec![1, 4],
            then: 1,
        }]);
        assert_eq!(err(r).field, "rule_list[0].when[1]");
        let mut r = good();
        r.rules = None;
        r.rule_list = Some(vec![RawRule {
            when: vec![1, 1],
            then: 0,
        }]);
        assert_eq!(err(r).field, "rule_list[0].then");
        let mut r = good();
        r.rules = None;
        r.rule_list = Some(vec![RawRule {
            when: vec![0, 0],
            then: 1,
        }]);
        assert_eq!(err(r).field, "rule_list[0].when");
        let mut r = good();
        r.rules = None;
        r.rule_list = Some(vec![RawRule {
            when: vec![1],
            then: 1,
        }]);
        assert_eq!(err(r).field, "rule_list[0].when");
    }

    #[test]
    fn refuses_uncovered_universe() {
        // Gap between two triangles.
        let mut r = good();
        r.inputs[1].sets = vec![
            set(Shape::LeftShoulder, &[0.0, 0.4]),
            set(Shape::Triangle, &[0.5, 0.7, 0.9]),
            set(Shape::RightShoulder, &[0.8, 1.0]),
        ];
        let e = err(r);
        assert_eq!(e.field, "inputs[1].sets");
        assert!(
            e.message
                .contains("at x = 0.4 (the gap extends to x = 0.5)"),
            "{e}"
        );
        // An open gap between two vertical edges (both corners covered).
        let mut r = good();
        r.inputs[1].sets = vec![
            set(Shape::Trapezoid, &[0.0, 0.0, 0.3, 0.3]),
            set(Shape::Trapezoid, &[0.5, 0.5, 1.0, 1.0]),
        ];
        r.rules = Some(table(&[&[1, 1], &[1, 2], &[2, 3]]));
        let e = err(r);
        assert_eq!(e.field, "inputs[1].sets");
        assert!(e.message.contains("between x = 0.3 and x = 0.5"), "{e}");
        // A single uncovered point where two triangles touch.
        let mut r = good();
        r.inputs[0].sets = vec![
            set(Shape::Trapezoid, &[0.0, 0.0, 0.2, 0.5]),
            set(Shape::Triangle, &[0.5, 0.7, 1.0]),
            set(Shape::RightShoulder, &[0.9, 1.0]),
        ];
        let e = err(r);
        assert_eq!(e.field, "inputs[0].sets");
        assert!(e.message.contains("at x = 0.5"), "{e}");
        // An edge of the universe with zero membership (a triangle instead of a shoulder).
        let mut r = good();
        r.inputs[0].sets[0] = set(Shape::Triangle, &[0.0, 0.0, 0.5]);
        assert!(
            FuzzySystem::new(r).is_ok(),
            "vertical edge at the universe minimum covers it"
        );
        let mut r = good();
        r.inputs[0].sets[0] = set(Shape::Triangle, &[0.0, 0.25, 0.5]);
        let e = err(r);
        assert_eq!(e.field, "inputs[0].sets");
        assert!(e.message.contains("at x = 0"), "{e}");
        // The output need not be covered.
        let mut r = good();
        r.output.sets[1] = set(Shape::Triangle, &[0.45, 0.5, 0.55]);
        assert!(FuzzySystem::new(r).is_ok());
    }

    #[test]
    fn refuses_malformed_table_shape() {
        let mut r = good();
        r.rules = Some(table(&[&[1, 1, 2], &[1, 2, 3]]));
        let e = err(r);
        assert_eq!(e.field, "rules");
        assert!(
            e.message
                .contains("3 entries, one per set of input 0 `x`, got 2"),
            "{e}"
        );
        let mut r = good();
        r.rules = Some(table(&[&[1, 1, 2], &[1, 2, 3, 3], &[2, 3, 3]]));
        let e = err(r);
        assert_eq!(e.field, "rules[1]");
        assert!(e.message.contains("input 1 `y`, got 4"), "{e}");
        let mut r = good();
        r.rules = Some(RuleTable::Table(vec![
            RuleTable::Cell(1),
            RuleTable::Cell(2),
            RuleTable::Cell(3),
        ]));
        assert_eq!(err(r).field, "rules[0]");
        let mut r = good();
        r.rules = Some(RuleTable::Cell(1));
        assert_eq!(err(r).field, "rules");
        let mut r = good();
        r.rules = Some(RuleTable::Table(vec![
            table(&[&[1], &[1], &[1]]),
            table(&[&[1], &[1], &[1]]),
            table(&[&[1], &[1], &[1]]),
        ]));
        let e = err(r);
        assert_eq!(e.field, "rules[0][0]");
        assert!(e.message.contains("got a list"), "{e}");
        let mut r = good();
        r.rules = Some(table(&[&[0, 0, 0], &[0, 0, 0], &[0, 0, 0]]));
        assert_eq!(err(r).field, "rules");
        let mut r = good();
        r.rule_list = Some(vec![RawRule {
            when: vec![1, 1],
            then: 1,
        }]);
        assert_eq!(err(r).field, "rules", "both forms");
        let mut r = good();
        r.rules = None;
        assert_eq!(err(r).field, "rules", "neither form");
    }

    #[test]
    fn refuses_bad_sets_and_variables() {
        type Edit = Box<dyn Fn(&mut RawFuzzySystem)>;
        let cases: Vec<(Edit, &str, &str)> = vec![
            (
                Box::new(|r| r.inputs[1].sets[1].points = vec![0.5, 0.2, 1.0]),
                "inputs[1].sets[1].points",
                "non-decreasing",
            ),
            (
                Box::new(|r| r.inputs[0].sets[1].points = vec![0.0, 0.5]),
                "inputs[0].sets[1].points",
                "a triangle takes 3 points, got 2",
            ),
            (
                Box::new(|r| r.output.sets[2].points = vec![0.6, 0.8, 1.2]),
                "output.sets[2].points",
                "inside the universe [0, 1]",
            ),
            (
                Box::new(|r| r.output.sets[0].points = vec![0.3, 0.3, 0.3]),
                "output.sets[0].points",
                "positive width",
            ),
            (
                Box::new(|r| r.output.sets[0].points = vec![0.0, f64::NAN, 0.3]),
                "output.sets[0].points",
                "finite",
            ),
            (
                Box::new(|r| r.inputs[0].universe = [1.0, 1.0]),
                "inputs[0].universe",
                "min < max",
            ),
            (
                Box::new(|r| r.inputs[1].sets.clear()),
                "inputs[1].sets",
                "1 to 32 sets",
            ),
            (
                Box::new(|r| {
                    r.inputs.pop();
                }),
                "inputs",
                "2 to 8 inputs",
            ),
            (Box::new(|r| r.version = 2), "version", "must be 1"),
            (Box::new(|r| r.output.name.clear()), "output.name", "empty"),
        ];
        for (edit, field, msg) in cases {
            let mut r = good();
            edit(&mut r);
            let e = err(r);
            assert_eq!(e.field, field, "{e}");
            assert!(e.message.contains(msg), "{e}");
        }
    }

    #[test]
    fn yaml_errors_name_the_file_and_field() {
        let text = builtin_rule_base("fuzzy_efficiency").unwrap();
        let bad = text.replacen("  - [ 7,  6,  6,  5,", "  - [ 7,  6.5,  6,  5,", 1);
        let e = FuzzySystem::from_yaml(&bad, "eff.yaml")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("eff.yaml: rules[0][1]"), "{e}");
        assert!(e.contains("whole number"), "{e}");
        let bad = text.replacen("  - [ 7,  6,  6,  5,", "  - [ 7, 12,  6,  5,", 1);
        let e = FuzzySystem::from_yaml(&bad, "eff.yaml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("eff.yaml: rules[0][1]: must be an output set index 1..=11"),
            "{e}"
        );
        let bad = text.replacen(
            "shape: triangle, points: [1.0, 2.0, 3.0]",
            "shape: triangle, points: [1.0, 2.0, 0.5]",
            1,
        );
        let e = FuzzySystem::from_yaml(&bad, "eff.yaml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("eff.yaml: inputs[0].sets[1].points: must be non-decreasing"),
            "{e}"
        );
        let bad = text.replacen("aggregation: max", "aggregation: max\nsmoothing: 3", 1);
        let e = FuzzySystem::from_yaml(&bad, "eff.yaml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("smoothing"), "{e}");
        // Through serde's try_from as well.
        assert!(serde_yaml::from_str::<FuzzySystem>(text).is_ok());
        let e = serde_yaml::from_str::<FuzzySystem>(&bad)
            .unwrap_err()
            .to_string();
        assert!(e.contains("smoothing"), "{e}");
    }

    // --------------------------------------------------------------------------------------------
    // Built-ins

    #[test]
    fn builtins_parse_with_provenance() {
        let names: Vec<&str> = builtin_rule_bases().iter().map(|(n, _)| *n).collect();
        assert_eq!(names, ["fuzzy_efficiency", "fuzzy_fuel", "fuzzy_emissions"]);
        for (name, _) in builtin_rule_bases() {
            let sys = FuzzySystem::builtin(name).unwrap();
            assert_eq!(sys.info().name(), *name);
            assert!(sys.info().licence().unwrap().contains("ADVISOR license"));
            let src = sys.info().source().unwrap();
            assert_eq!(
                src.repository.as_deref(),
                Some("sateesh12/impact-of-uc-on-li-ion")
            );
            assert_eq!(sys.aggregation(), Aggregation::Max);
            assert_eq!(sys.inputs().len(), 2);
            assert_eq!(sys.inputs()[0].name(), "torque_request_scaled");
            assert_eq!(sys.inputs()[1].name(), "soc_scaled");
            for v in sys.inputs() {
                assert_eq!(v.universe(), [1.0, 11.0]);
                assert_eq!(v.sets().len(), 11);
            }
            assert_eq!(sys.output().universe(), [0.0, 12.0]);
            assert_eq!(sys.output().sets().len(), 11);
            assert_eq!(sys.rule_count(), 121);
            // Everywhere defined and inside the output universe.
            let mut rng = Rng(99);
            for _ in 0..1000 {
                let u = sys
                    .try_eval(&[rng.range(0.0, 12.0), rng.range(0.0, 12.0)])
                    .unwrap();
                assert!((0.0..=12.0).contains(&u));
            }
        }
        assert!(builtin_rule_base("nope").is_none());
        let e = FuzzySystem::builtin("nope").unwrap_err().to_string();
        assert!(
            e.contains("fuzzy_efficiency, fuzzy_fuel, fuzzy_emissions"),
            "{e}"
        );
        let e = FuzzySystem::load("missing/file.yaml", Path::new("/nonexistent")).unwrap_err();
        assert!(matches!(e, Error::Io { .. }));
        assert!(FuzzySystem::load("Fuzzy_Emissions", Path::new(".")).is_ok());
    }
}
