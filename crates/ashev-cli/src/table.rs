//! The comparison table of `ashev run`, laid out as the study's Table 3: a block per scenario, one row
//! per [headline metric](ashev_core::record::headline) (its unit beside it), one column per variant in
//! the scenario's order and, after each variant that has a reference, its change in per cent against
//! it: the reference its scenario's `compare: {pairs: ...}` gives it, else the baseline (`compare:
//! {baseline: ...}`, default the first variant; a sweep's runs: the first run).
//!
//! A sweep's runs are summarised per metric in the text and Markdown forms ([`crate::sweep_table`]).
//!
//! Forms (`--table`): `text` (aligned, values to [`SIGNIFICANT`] significant digits, under 100 columns
//! for four variants, a line under the block naming the references, and a note for a semi-active damper, whose valve power
//! is not modelled), `markdown` (the same cells as a
//! GitHub table), `csv` (one row per scenario, metric and variant, full precision, for Python's `csv`
//! module or pandas) and `json` (the blocks as data, full precision). The csv and json forms name a
//! metric by its summary path (`metric`, its value as the summary holds it, in the unit the path
//! spells) and give the table's label beside it (`label`). Δ % is `100 (v - v_ref) / |v_ref|`, absent
//! when the reference's value is 0 or either value is missing.
use ashev_core::output::metric_values;
use ashev_core::record::headline::{Headline, HEADLINE_METRICS};
use ashev_core::record::Summary;
use ashev_core::report::semi_active_note;
use ashev_core::ride::SEMI_ACTIVE_DESCRIPTION;
use ashev_core::scenario::Compare;
use serde_json::json;

/// Significant digits of the text and Markdown forms.
pub const SIGNIFICANT: usize = 4;

/// How the table is printed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum TableForm {
    /// Aligned plain text.
    Text,
    /// A GitHub Markdown table per scenario.
    Markdown,
    /// Comma-separated values: scenario, metric, label, variant, value, reference, delta_pct.
    Csv,
    /// The blocks as one JSON document.
    Json,
}

/// One scenario's block: its variants in run order and the metrics some variant has, each with its
/// values (in the shown unit) per variant.
struct Block<'a> {
    scenario: &'a str,
    variants: Vec<(&'a str, &'a Summary)>,
    /// Per variant, the index of its reference among `variants`.
    refs: Vec<Option<usize>>,
    /// Per metric, the values per variant in the shown unit and as the summary holds them.
    metrics: Vec<MetricRow>,
}

/// A metric, its values per variant in the shown unit, and as the summary holds them.
type MetricRow = (&'static Headline, Vec<Option<f64>>, Vec<Option<f64>>);

/// Group `(scenario, variant, summary)` rows into blocks, scenarios in order of first appearance.
fn blocks<'a>(
    done: &'a [(&'a str, &'a str, Summary)],
    compares: &[(&str, &Compare)],
) -> Vec<Block<'a>> {
    let mut out: Vec<Block<'a>> = Vec::new();
    for (scenario, variant, summary) in done {
        let at = match out.iter().position(|b| b.scenario == *scenario) {
            Some(i) => i,
            None => {
                out.push(Block {
                    scenario,
                    variants: Vec::new(),
                    refs: Vec::new(),
                    metrics: Vec::new(),
                });
                out.len() - 1
            }
        };
        out[at].variants.push((variant, summary));
    }
    let paths: Vec<String> = HEADLINE_METRICS
        .iter()
        .map(|m| m.path.to_string())
        .collect();
    for b in &mut out {
        let compare = compares.iter().find(|(n, _)| *n == b.scenario).map(|c| c.1);
        let pos = |n: &str| b.variants.iter().position(|(v, _)| *v == n);
        b.refs = (0..b.variants.len())
            .map(|i| match compare {
                Some(c) => pos(c.reference_of(b.variants[i].0)?),
                None => (i > 0).then_some(0),
            })
            .collect();
        // Per variant, every metric's value (one pass over its summary).
        let per_variant: Vec<Vec<Option<f64>>> = b
            .variants
            .iter()
            .map(|(_, s)| metric_values(s, &paths))
            .collect();
        b.metrics = HEADLINE_METRICS
            .iter()
            .enumerate()
            .map(|(i, m)| {
                let raw: Vec<Option<f64>> = per_variant.iter().map(|v| v[i]).collect();
                let vals: Vec<Option<f64>> = raw.iter().map(|v| v.map(|x| x * m.scale)).collect();
                (m, vals, raw)
            })
            .filter(|(_, vals, _)| vals.iter().any(Option::is_some))
            .collect();
    }
    out
}

/// `100 (v - reference) / |reference|`; None when either is missing or the reference is 0.
fn delta_pct(first: Option<f64>, v: Option<f64>) -> Option<f64> {
    match (first, v) {
        (Some(a), Some(b)) if a != 0.0 => Some(100.0 * (b - a) / a.abs()),
        _ => None,
    }
}

/// `v` to `digits` significant digits, in plain notation for magnitudes in [1e-3, 1e6) and in
/// scientific notation outside it; `0` for zero.
pub fn significant(v: f64, digits: usize) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    if !v.is_finite() {
        return v.to_string();
    }
    let digits = digits.max(1);
    let magnitude = v.abs().log10().floor() as i32;
    if !(-3..6).contains(&magnitude) {
        return format!("{:.*e}", digits - 1, v);
    }
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    let s = format!("{v:.decimals$}");
    // Rounding may carry into a new digit (9.99996 -> 10.000): one decimal fewer keeps the count.
    let carried = s
        .parse::<f64>()
        .is_ok_and(|r| r.abs() >= 10f64.powi(magnitude + 1));
    if carried && decimals > 0 {
        format!("{v:.*}", decimals - 1)
    } else {
        s
    }
}

fn cell(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), |v| significant(v, SIGNIFICANT))
}

fn delta_cell(d: Option<f64>) -> String {
    d.map_or_else(|| "-".to_string(), |d| format!("{d:+.1}"))
}

/// The cells of a block: a header row and one row per metric, label first.
fn grid(b: &Block<'_>) -> Vec<Vec<String>> {
    let mut header = vec![b.scenario.to_string()];
    for (i, (name, _)) in b.variants.iter().enumerate() {
        header.push((*name).to_string());
        if b.refs[i].is_some() {
            header.push(DELTA.to_string());
        }
    }
    let mut rows = vec![header];
    for (m, vals, _) in &b.metrics {
        let mut row = vec![format!("{} [{}]", m.label, m.unit)];
        for (i, v) in vals.iter().enumerate() {
            row.push(cell(*v));
            if let Some(r) = b.refs[i] {
                row.push(delta_cell(delta_pct(vals[r], *v)));
            }
        }
        rows.push(row);
    }
    rows
}

/// The header of a Δ % column.
const DELTA: &str = "Δ %";

/// The line under a block naming each Δ %'s reference, grouped by reference; empty without Δ %.
fn references(b: &Block<'_>) -> String {
    let mut groups: Vec<(usize, Vec<&str>)> = Vec::new();
    for (i, r) in b.refs.iter().enumerate() {
        let Some(r) = *r else { continue };
        match groups.iter_mut().find(|(g, _)| *g == r) {
            Some((_, names)) => names.push(b.variants[i].0),
            None => groups.push((r, vec![b.variants[i].0])),
        }
    }
    match groups.as_slice() {
        [] => return String::new(),
        [(r, _)] => return format!("{DELTA}: against {}\n", b.variants[*r].0),
        _ => {}
    }
    let parts: Vec<String> = groups
        .iter()
        .map(|(r, names)| format!("{} against {}", names.join(", "), b.variants[*r].0))
        .collect();
    format!("{DELTA}: {}\n", parts.join("; "))
}

/// The note under a block with a semi-active variant: its valve power is not modelled (why its AS
/// energy is 0 beside a nonzero AS mean power); empty otherwise.
fn notes(b: &Block<'_>) -> String {
    let semi: Vec<&str> = b
        .variants
        .iter()
        .filter(|(_, s)| s.run.suspension.starts_with(SEMI_ACTIVE_DESCRIPTION))
        .map(|(n, _)| *n)
        .collect();
    if semi.is_empty() {
        return String::new();
    }
    crate::sweep_table::wrap(&format!("note: {}", semi_active_note(&semi)), 6)
}

/// Width a header name may take on one line before it wraps at its underscores.
const NAME_WRAP: usize = 10;

/// A variant name as header lines: its `_`-separated words filled greedily into lines of at most
/// `NAME_WRAP` characters (a longer word keeps its own line).
fn wrap_name(name: &str) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in name.split('_') {
        match lines.last_mut() {
            Some(l) if l.chars().count() + 1 + word.chars().count() <= NAME_WRAP => {
                l.push('_');
                l.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

fn text(blocks: &[Block<'_>]) -> String {
    let mut out = String::new();
    for (k, b) in blocks.iter().enumerate() {
        if k > 0 {
            out.push('\n');
        }
        let rows = grid(b);
        // The header's variant names wrap at underscores, bottom-aligned; the scenario name is on top.
        let header: Vec<Vec<String>> = rows[0]
            .iter()
            .enumerate()
            .map(|(c, h)| {
                if c == 0 {
                    vec![h.clone()]
                } else {
                    wrap_name(h)
                }
            })
            .collect();
        let depth = header.iter().map(Vec::len).max().unwrap_or(1);
        let n = rows[0].len();
        let width = |c: usize| {
            let body = rows[1..]
                .iter()
                .map(|r| r[c].chars().count())
                .max()
                .unwrap_or(0);
            let head = header[c]
                .iter()
                .map(|l| l.chars().count())
                .max()
                .unwrap_or(0);
            body.max(head)
        };
        let widths: Vec<usize> = (0..n).map(width).collect();
        let is_delta = |c: usize| c > 0 && rows[0][c] == DELTA;
        let line = |cells: &[String]| {
            let mut l = String::new();
            for (c, s) in cells.iter().enumerate() {
                let pad = widths[c] - s.chars().count();
                if c == 0 {
                    l.push_str(s);
                    l.push_str(&" ".repeat(pad));
                } else {
                    l.push_str(if is_delta(c) { " " } else { "  " });
                    l.push_str(&" ".repeat(pad));
                    l.push_str(s);
                }
            }
            l.trim_end().to_string()
        };
        for d in 0..depth {
            let cells: Vec<String> = header
                .iter()
                .enumerate()
                .map(|(c, h)| {
                    let top = depth - h.len();
                    if c == 0 {
                        if d == 0 {
                            h[0].clone()
                        } else {
                            String::new()
                        }
                    } else if d >= top {
                        h[d - top].clone()
                    } else {
                        String::new()
                    }
                })
                .collect();
            out.push_str(&line(&cells));
            out.push('\n');
        }
        let total: usize = widths.iter().sum::<usize>()
            + (1..n)
                .map(|c| if is_delta(c) { 1 } else { 2 })
                .sum::<usize>();
        out.push_str(&"-".repeat(total));
        out.push('\n');
        for row in &rows[1..] {
            out.push_str(&line(row));
            out.push('\n');
        }
        out.push_str(&references(b));
        out.push_str(&notes(b));
    }
    out
}

fn markdown(blocks: &[Block<'_>]) -> String {
    let mut out = String::new();
    for (k, b) in blocks.iter().enumerate() {
        if k > 0 {
            out.push('\n');
        }
        let rows = grid(b);
        for (r, row) in rows.iter().enumerate() {
            out.push_str(&format!("| {} |\n", row.join(" | ")));
            if r == 0 {
                let rule: Vec<&str> = (0..row.len())
                    .map(|c| if c == 0 { ":--" } else { "--:" })
                    .collect();
                out.push_str(&format!("|{}|\n", rule.join("|")));
            }
        }
        let refs = references(b) + &notes(b);
        if !refs.is_empty() {
            out.push('\n');
            out.push_str(&refs);
        }
    }
    out
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn number(v: Option<f64>) -> String {
    v.map_or_else(String::new, |v| format!("{v:?}"))
}

fn csv(blocks: &[Block<'_>]) -> String {
    let mut out = String::from("scenario,metric,label,variant,value,reference,delta_pct\n");
    for b in blocks {
        for (m, _, raw) in &b.metrics {
            for (i, ((variant, _), v)) in b.variants.iter().zip(raw).enumerate() {
                let r = b.refs[i];
                let d = r.and_then(|r| delta_pct(raw[r], *v));
                let fields = [
                    csv_field(b.scenario),
                    csv_field(m.path),
                    csv_field(m.label),
                    csv_field(variant),
                    number(*v),
                    csv_field(r.map_or("", |r| b.variants[r].0)),
                    number(d),
                ];
                out.push_str(&fields.join(","));
                out.push('\n');
            }
        }
    }
    out
}

fn json_form(blocks: &[Block<'_>]) -> String {
    let doc: Vec<serde_json::Value> = blocks
        .iter()
        .map(|b| {
            let metrics: Vec<serde_json::Value> = b
                .metrics
                .iter()
                .map(|(m, _, raw)| {
                    let deltas: Vec<Option<f64>> = (0..raw.len())
                        .map(|i| b.refs[i].and_then(|r| delta_pct(raw[r], raw[i])))
                        .collect();
                    json!({"metric": m.path, "label": m.label, "values": raw, "delta_pct": deltas})
                })
                .collect();
            let variants: Vec<&str> = b.variants.iter().map(|(n, _)| *n).collect();
            let refs: Vec<Option<&str>> =
                b.refs.iter().map(|r| r.map(|r| b.variants[r].0)).collect();
            json!({"scenario": b.scenario, "variants": variants, "references": refs, "metrics": metrics})
        })
        .collect();
    let mut s = serde_json::to_string_pretty(&doc).unwrap_or_else(|_| "[]".to_string());
    s.push('\n');
    s
}

/// The table of `(scenario, variant, summary)` rows in the form asked for.
/// `compares` holds each scenario's declared comparison (a scenario not in it: against its first
/// variant).
pub fn render(
    done: &[(&str, &str, Summary)],
    form: TableForm,
    compares: &[(&str, &Compare)],
) -> String {
    let b = blocks(done, compares);
    match form {
        TableForm::Text => text(&b),
        TableForm::Markdown => markdown(&b),
        TableForm::Csv => csv(&b),
        TableForm::Json => json_form(&b),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits_by_hand() {
        assert_eq!(significant(6.98765, 4), "6.988");
        assert_eq!(significant(0.0123456, 4), "0.01235");
        assert_eq!(significant(1234.56, 4), "1235");
        assert_eq!(significant(123456.0, 4), "123456");
        assert_eq!(significant(-2.5, 4), "-2.500");
        assert_eq!(significant(9.99996, 4), "10.00");
        assert_eq!(significant(0.0, 4), "0");
        assert_eq!(significant(1.5e-5, 4), "1.500e-5");
        assert_eq!(significant(2.0e7, 4), "2.000e7");
    }

    #[test]
    fn delta_is_against_the_reference_and_absent_for_a_zero_base() {
        assert_eq!(delta_pct(Some(2.0), Some(3.0)), Some(50.0));
        assert_eq!(delta_pct(Some(-2.0), Some(-1.0)), Some(50.0));
        assert_eq!(delta_pct(Some(0.0), Some(1.0)), None);
        assert_eq!(delta_pct(None, Some(1.0)), None);
    }

    #[test]
    fn csv_fields_are_quoted_only_when_needed() {
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"x\""), "\"say \"\"x\"\"\"");
        assert_eq!(csv_field("plain"), "plain");
    }
}
