//! Mamdani fuzzy inference with two inputs and one output, configured from data and checked when it is
//! built. Nothing here knows about vehicles; the HEV controller scales its signals into the universes of
//! a [`FuzzySystem`] and back.
//!
//! # Inference
//!
//! * **Membership functions**: triangles `[a, b, c]`, trapezoids `[a, b, c, d]` and open "shoulders" at the
//!   universe edges (`left_shoulder: [c, d]` is 1 from the universe minimum up to `c` and falls to 0 at `d`;
//!   `right_shoulder: [a, b]` rises from 0 at `a` to 1 at `b` and stays 1 up to the universe maximum).
//!   Every shape is stored as a trapezoid with corners `a ≤ b ≤ c ≤ d`; μ(x) = 1 on `[b, c]`, linear on
//!   `(a, b)` and `(c, d)`, 0 outside `(a, d)`. Vertical edges (`a = b` or `c = d`) are allowed.
//! * **Inputs outside their universe are clamped** to its edge before fuzzification (a shoulder set thus
//!   saturates beyond the edge, as in ADVISOR). A NaN input gives a NaN output ([`FuzzySystem::eval2`]).
//! * **Premise**: min of the two input memberships (AND); the rule for input 0 in set i and input 1 in
//!   set j is cell `rules[i][j]` of the table. **Implication**: min (the rule's output set is clipped at
//!   the premise value w). **Aggregation**: [`Aggregation::Max`] (standard Mamdani, the default) or
//!   [`Aggregation::Sum`] (each fired rule's clipped set counted separately, ADVISOR's `mfuzzy_*.m`
//!   formula).
//! * **Defuzzification**: centre of gravity u = ∫x·μ(x) dx / ∫μ(x) dx, computed **exactly** (no sampling
//!   of the universe). A trapezoid `[a, b, c, d]` clipped at w is the trapezoid `[a, a + w·(b − a),
//!   d − w·(d − c), d]` of height w; a straight stretch from (x0, y0) to (x1, y1) has area
//!   (x1 − x0)·(y0 + y1)/2 and moment (x1 − x0)·(x0·(2·y0 + y1) + x1·(y0 + 2·y1))/6.
//!   With sum aggregation the centroid is Σ moment_k / Σ area_k over the fired rules, each clipped
//!   trapezoid integrated as its three stretches. With max aggregation each output set counts once, at
//!   its strongest firing, and the aggregated set is the upper envelope of the clipped trapezoids. It is
//!   integrated as the sum of the clipped pieces (each in closed form) less the excess Σ pieces − max
//!   pieces where pieces overlap, and the excess is integrated by levels: at level y every piece that is on
//!   above y is an interval whose ends are straight lines in y (`a + y·(b − a)`, `d − y·(d − c)`), the
//!   excess at that level is the length covered more than once, and between the levels where two of those
//!   lines cross or a piece ends it is a sum of bands between two straight lines, each integrated in
//!   closed form (area ∫(U − L) dy, moment ∫(U² − L²)/2 dy). The intervals only shrink as y rises, so
//!   the walk up the levels stops at the first stretch at whose top no two overlap. The levels where two
//!   output sets' lines cross depend on the sets only and are found once per system.
//! * **Cost**: only the sets with μ > 0 at an input (usually two) take part: the sorted corners of an
//!   input's sets cut its universe into cells, and each cell lists the sets that are on there with their
//!   membership as a line (built once, `index.rs`). So only the rules that can fire are looked at (at
//!   most 4 for the ADVISOR rule bases); evaluation uses fixed-size stack buffers (at most [`MAX_SETS`]
//!   sets per variable, 4 when no more can be on or fire at once) and never allocates.
//! * **No rule fires**: with input sets that cover their universes (checked) and a full rule table this
//!   cannot happen. It can with a table holding `0` (no rule); then [`FuzzySystem::eval2`] returns the
//!   midpoint of the output universe.
//!
//! # File format
//!
//! A YAML file with the common map header (`version: 1`, `name`, `description`, optional `source`,
//! `licence`, `notes`, see [`crate::map_file`]) and
//!
//! ```yaml
//! aggregation: max            # or sum; default max
//! inputs:                     # exactly 2 inputs, in the order eval2() takes them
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
//! rules:                      # table of 1-based output-set indices, 0 = no rule
//!   - [7, 6, 6, 5]            # rules[i][j]: input 0 in set i+1 AND input 1 in set j+1
//!   - ...
//! ```
//!
//! `rules` has one row per set of input 0 and one entry per set of input 1. Unknown keys are refused;
//! every check failure names the field (`inputs[1].sets[3].points`, `rules[4][7]`, ...).
//!
//! # Built-in rule bases
//!
//! ADVISOR 2003's fuzzy parallel-HEV controller rule bases (efficiency, fuel use, emissions) are converted by
//! `maps/controllers/convert_ptc_fuzzy.py` into `maps/controllers/*.yaml` and embedded in the binary
//! ([`crate::resources`], kind rule base): [`FuzzySystem::builtin`].

mod index;
mod infer;
mod load;
mod set;
#[cfg(test)]
mod tests;

use std::path::Path;

use serde::Deserialize;

use crate::error::{Invalid, Result};
use crate::map_file::{self, ComponentMap, MapInfo};
use crate::resources::ResourceKind;

use index::OnIndex;
use infer::{infer, Outcome, OutputSets, FEW};
use load::{rule_table, variable};
pub use load::{RawFuzzySet, RawFuzzySystem, RawVariable, RuleTable};
pub use set::{Aggregation, FuzzySet, Shape, Variable, INPUTS, MAX_SETS};

/// A checked two-input Mamdani fuzzy system (see the [module documentation](self) for the inference and
/// the format).
///
/// Built by [`FuzzySystem::new`] from a [`RawFuzzySystem`], by deserialisation (which goes through the same
/// checks), from YAML text ([`FuzzySystem::from_yaml`]) or from a built-in name ([`FuzzySystem::builtin`]).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "RawFuzzySystem")]
pub struct FuzzySystem {
    info: MapInfo,
    aggregation: Aggregation,
    inputs: [Variable; INPUTS],
    output: Variable,
    /// Row-major rule table: cell `i·n1 + j` (n1 = set count of input 1) is the 1-based output set of
    /// the rule "input 0 in set i and input 1 in set j" (0-based i, j), 0 = no rule.
    rules: Vec<u8>,
    rule_count: usize,
    /// Per input, the sets that are on in each stretch of its universe (derived from `inputs`).
    index: [OnIndex; INPUTS],
    /// The output sets with the widths of their edges and the levels where their edges cross (derived
    /// from `output`).
    shapes: OutputSets,
    /// No input has more than [`FEW`] sets on at once and no more than [`FEW`] output sets can fire at
    /// once: inference runs with buffers of that size.
    few: bool,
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
    /// has no name; not exactly [`INPUTS`] inputs; a universe that is not finite with `min < max`; no sets
    /// or more than [`MAX_SETS`]; set points of the wrong count for the shape, not finite, decreasing,
    /// degenerate (`a = d`) or outside the universe; input sets that leave a point of their universe with
    /// zero membership in every set; a rule table whose shape does not match the inputs' set counts or
    /// whose entries are outside `0..=n_out`; no rule at all.
    pub fn new(raw: RawFuzzySystem) -> std::result::Result<Self, Invalid> {
        let info = MapInfo::from_header(raw.header)?;
        let n = raw.inputs.len();
        if n != INPUTS {
            return Err(Invalid::new(
                "inputs",
                format!("must have exactly {INPUTS} inputs, got {n}"),
            ));
        }
        let inputs: Vec<Variable> = raw
            .inputs
            .into_iter()
            .enumerate()
            .map(|(i, v)| variable(v, true).map_err(|e| e.within(&format!("inputs[{i}]"))))
            .collect::<std::result::Result<_, _>>()?;
        let inputs: [Variable; INPUTS] = inputs.try_into().expect("input count checked above");
        let output = variable(raw.output, false).map_err(|e| e.within("output"))?;
        let (rules, rule_count) = rule_table(&raw.rules, &inputs, output.sets.len())?;
        let index = [OnIndex::new(&inputs[0]), OnIndex::new(&inputs[1])];
        let (on0, on1) = (index[0].most_on(), index[1].most_on());
        let few = on0.max(on1) <= FEW && (on0 * on1).min(output.sets.len()) <= FEW;
        let shapes = OutputSets::new(output.sets.iter().map(|s| s.corners));
        Ok(Self {
            info,
            aggregation: raw.aggregation,
            inputs,
            output,
            rules,
            rule_count,
            index,
            shapes,
            few,
        })
    }

    /// Parse and check a system from YAML text; `file` names it in errors ([`Error::Data`] with the field).
    ///
    /// [`Error::Data`]: crate::error::Error::Data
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

    /// The two input variables, in the order [`FuzzySystem::eval2`] takes them.
    pub fn inputs(&self) -> &[Variable; INPUTS] {
        &self.inputs
    }

    /// The output variable.
    pub fn output(&self) -> &Variable {
        &self.output
    }

    /// Number of rules (non-zero table cells).
    pub fn rule_count(&self) -> usize {
        self.rule_count
    }

    /// The inference of this system at `x` ([`infer`]), before the fallbacks of [`FuzzySystem::eval2`].
    #[inline]
    fn infer(&self, x: [f64; INPUTS]) -> Outcome {
        let (inputs, index, rules, shapes) = (&self.inputs, &self.index, &self.rules, &self.shapes);
        if self.few {
            infer::<FEW>(inputs, index, rules, shapes, self.aggregation, x)
        } else {
            infer::<MAX_SETS>(inputs, index, rules, shapes, self.aggregation, x)
        }
    }

    /// The crisp output for input 0 = `x0` and input 1 = `x1`, in the output variable's units.
    ///
    /// Inputs outside their universe are clamped to it. Returns NaN if an input is NaN, and the midpoint
    /// of the output universe if no rule fires (impossible with a full rule table, since the input sets
    /// cover their universes). Never allocates.
    #[inline]
    pub fn eval2(&self, x0: f64, x1: f64) -> f64 {
        match self.infer([x0, x1]) {
            Outcome::Value(v) => v,
            Outcome::NoRuleFired => 0.5 * (self.output.universe[0] + self.output.universe[1]),
            Outcome::BadInput => f64::NAN,
        }
    }
}
