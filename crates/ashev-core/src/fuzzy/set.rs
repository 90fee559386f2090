//! What a fuzzy system is made of, checked: its fuzzy sets (trapezoid corners), its variables (a universe
//! and its sets), the aggregation of the fired rules, and the fixed sizes.

use serde::{Deserialize, Serialize};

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

    pub(super) fn name(self) -> &'static str {
        match self {
            Shape::Triangle => "triangle",
            Shape::Trapezoid => "trapezoid",
            Shape::LeftShoulder => "left_shoulder",
            Shape::RightShoulder => "right_shoulder",
        }
    }
}

/// Number of inputs of a fuzzy system (the HEV controller's scaled torque request and scaled SOC).
pub const INPUTS: usize = 2;

/// Most fuzzy sets per input or output variable (fixed so that evaluation needs no heap allocation).
pub const MAX_SETS: usize = 32;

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

/// A checked fuzzy set: a membership function stored as trapezoid corners `a ≤ b ≤ c ≤ d`, `a < d`.
#[derive(Debug, Clone, PartialEq)]
pub struct FuzzySet {
    pub(super) name: String,
    pub(super) shape: Shape,
    pub(super) corners: [f64; 4],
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
pub(super) fn membership(k: &[f64; 4], x: f64) -> f64 {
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
    pub(super) name: String,
    pub(super) description: String,
    pub(super) universe: [f64; 2],
    pub(super) sets: Vec<FuzzySet>,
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
}
