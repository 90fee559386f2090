//! Tests of loading, checking and inference (fast path against the reference).

use super::centroid::{clipped_moments, envelope, union2, union3};
use super::load::fuzzy_set;
use super::reference::envelope_moments;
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
        include_str!("../../../../tests/fixtures/fuzzy/fuzzy_efficiency.csv"),
    ),
    (
        "fuzzy_fuel",
        include_str!("../../../../tests/fixtures/fuzzy/fuzzy_fuel.csv"),
    ),
    (
        "fuzzy_emissions",
        include_str!("../../../../tests/fixtures/fuzzy/fuzzy_emissions.csv"),
    ),
];

use crate::error::Error;
use crate::resources::{self, ResourceKind};

/// The built-in rule bases as `(name, text)`.
fn builtin_rule_bases() -> Vec<(&'static str, &'static str)> {
    resources::of_kind(ResourceKind::RuleBase)
        .map(|r| (r.name, r.text))
        .collect()
}

/// The text of a built-in rule base.
fn builtin_rule_base(name: &str) -> Option<&'static str> {
    resources::find(ResourceKind::RuleBase, name).map(|r| r.text)
}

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
        eprintln!("{name}: {rows} rows, max |rust - skfuzzy| = {worst:.3e} (tolerance {tol:.1e})");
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
        (Outcome::NoRuleFired, Outcome::NoRuleFired) | (Outcome::BadInput, Outcome::BadInput) => {
            0.0
        }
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
            eprintln!(
                "{name} ({aggregation:?}): {count} points, max |fast - reference| = {worst:.2e}"
            );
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
    let mu = |i: usize, k: usize| sys.inputs()[i].sets()[k].membership(sys.inputs()[i].clamp(x[i]));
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
        assert_eq!(sys.info().name(), name);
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
