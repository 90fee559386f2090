//! What the powertrain's specs share: [`Checked`], the proof that a spec passed its range checks (the
//! builders take it and check nothing again), and the YAML rule for the one-key mappings
//! (`powertrain: {conventional: ..}`, `strategy: {fuzzy: ..}`) whose value may be left empty.

use serde::Deserialize;

use crate::error::Invalid;

/// A spec that passed its `validate` (e.g. [`super::PowertrainSpec::check`]): what the builders
/// ([`super::Powertrain::build`], [`super::strategy::StrategySpec::build`],
/// [`super::strategy::fuzzy::FuzzyStrategy::new`]) take, so each value is checked in one place. A part of
/// a checked spec is checked.
#[derive(Debug)]
pub struct Checked<'a, T>(&'a T);

impl<T> Clone for Checked<'_, T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T> Copy for Checked<'_, T> {}

impl<'a, T> Checked<'a, T> {
    /// `value` as checked when `result` (its validation) is `Ok`.
    pub(crate) fn after(value: &'a T, result: Result<(), Invalid>) -> Result<Self, Invalid> {
        result.map(|()| Checked(value))
    }

    /// `part` of this checked value, itself checked (`part` must come from the value).
    pub(crate) fn part<U>(&self, part: &'a U) -> Checked<'a, U> {
        Checked(part)
    }

    /// The checked value.
    pub fn get(&self) -> &'a T {
        self.0
    }
}

impl<T> std::ops::Deref for Checked<'_, T> {
    type Target = T;
    fn deref(&self) -> &T {
        self.0
    }
}

/// Deserialise a key that is present as `Some`, a present null (`conventional:`) as the default.
pub(crate) fn present_or_default<'de, D, T>(d: D) -> Result<Option<T>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: Deserialize<'de> + Default,
{
    Ok(Some(Option::<T>::deserialize(d)?.unwrap_or_default()))
}
