//! The `compare:` section: which variant the others are measured against (Table 3's Δ %, the report's
//! reference traces), and pairs of a variant with its own reference.
//!
//! ```yaml
//! compare:
//!   baseline: conventional_passive      # default: the first variant
//!   pairs: {hev_active: hev_passive}    # variant: its reference (default: none)
//! ```
//!
//! A variant's Δ % is against its pair's reference when it has one, else against the baseline; the
//! baseline has none. Names must be declared variants (a sweep's declared variants, not its runs).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use serde_yaml::Value;

use super::path::FieldPath;
use super::source::Source;
use crate::error::Result;

/// The `compare:` section as written.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CompareSpec {
    /// The variant every other is compared with (default: the first variant).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub baseline: Option<String>,
    /// Pairs `variant: reference` (e.g. `{active: passive}`): the variant's Δ % is against its
    /// reference, and the report draws it over the reference.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub pairs: BTreeMap<String, String>,
}

/// A scenario's comparison, checked: the baseline and the pairs, by declared variant name.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Compare {
    /// The baseline variant (the first declared when the file names none).
    pub baseline: String,
    /// `(variant, reference)` pairs, in the order of the variants.
    pub pairs: Vec<(String, String)>,
}

impl Compare {
    /// The variant `v` is measured against: its pair's reference, else the baseline; `None` for the
    /// baseline itself.
    pub fn reference_of(&self, v: &str) -> Option<&str> {
        if let Some((_, r)) = self.pairs.iter().find(|(a, _)| a == v) {
            return Some(r);
        }
        (v != self.baseline).then_some(self.baseline.as_str())
    }

    /// Whether `v` is a reference: the baseline or some pair's reference.
    pub fn is_reference(&self, v: &str) -> bool {
        v == self.baseline || self.pairs.iter().any(|(_, r)| r == v)
    }
}

/// Read `compare:` (`raw`, or nothing) against the declared variant names (in file order).
pub(super) fn read(src: &Source<'_>, raw: Option<&Value>, names: &[String]) -> Result<Compare> {
    let at = FieldPath::root().key("compare");
    let spec: CompareSpec = match raw {
        None => CompareSpec::default(),
        Some(v) => serde_yaml::from_value(v.clone()).map_err(|e| {
            src.error(
                None,
                &at,
                format!(
                    "must be a mapping of `baseline: VARIANT` and `pairs: {{VARIANT: REFERENCE}}` \
                     ({e})"
                ),
            )
        })?,
    };
    let known = |name: &str, field: FieldPath| {
        if names.iter().any(|n| n == name) {
            Ok(())
        } else {
            Err(src.error(
                None,
                &field,
                format!(
                    "`{name}` is not a variant of this scenario (variants: {})",
                    names.join(", ")
                ),
            ))
        }
    };
    let baseline = match &spec.baseline {
        Some(b) => {
            known(b, at.clone().key("baseline"))?;
            b.clone()
        }
        None => names.first().cloned().unwrap_or_default(),
    };
    let mut pairs = Vec::new();
    for (a, r) in &spec.pairs {
        known(a, at.clone().key("pairs"))?;
        known(r, at.clone().key("pairs").key(a))?;
        if a == r {
            return Err(src.error(
                None,
                &at.clone().key("pairs").key(a),
                format!("`{a}` cannot be its own reference"),
            ));
        }
        pairs.push((a.clone(), r.clone()));
    }
    pairs.sort_by_key(|(a, _)| names.iter().position(|n| n == a));
    Ok(Compare { baseline, pairs })
}
