//! Tests of loading, checking and inference (against scikit-fuzzy, ADVISOR's m-file, quadrature and hand
//! computations).

use super::infer::{clipped_moments, envelope_moments};
use super::load::{fuzzy_set, variable};
use super::set::membership;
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
        header: crate::map_file::MapHeader {
            version: 1,
            name: "test".to_string(),
            description: "test system".to_string(),
            ..Default::default()
        },
        aggregation: Aggregation::Max,
        inputs,
        output,
        rules,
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
// Random systems against a brute-force evaluation

/// The neighbours of `x` one ulp away (x ≠ 0).
fn ulp_neighbours(x: f64) -> [f64; 2] {
    let b = x.to_bits();
    [f64::from_bits(b - 1), f64::from_bits(b + 1)]
}
/// Probe values for one input: a grid, the universe edges and beyond, every set corner and its ulp
/// neighbours.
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
/// A random rule table of shape `dims`, a fraction `zeros` of its cells 0 (no rule).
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

/// The crisp output by brute force, independently of the inference code: every cell of the table fires
/// at min of the two memberships, the aggregated membership μ(x) is evaluated pointwise, and μ is
/// linear between the sorted corners of the clipped sets and the points where two of their edges
/// cross, so on each such stretch two interior samples give its area and moment exactly. `None` if
/// nothing fires.
fn brute_force(sys: &FuzzySystem, x: [f64; 2]) -> Option<f64> {
    let mu = |i: usize| -> Vec<f64> {
        let v = &sys.inputs()[i];
        let [lo, hi] = v.universe();
        let x = x[i].clamp(lo, hi);
        v.sets().iter().map(|s| s.membership(x)).collect()
    };
    let (mu0, mu1) = (mu(0), mu(1));
    let n1 = mu1.len();
    let outputs = sys.output().sets();
    // (output set, strength) of every fired rule; for max, one entry per set at its strongest.
    let mut fired: Vec<(usize, f64)> = Vec::new();
    for (c, &out) in sys.rules.iter().enumerate() {
        let w = mu0[c / n1].min(mu1[c % n1]);
        if out == 0 || w <= 0.0 {
            continue;
        }
        let k = out as usize - 1;
        match (sys.aggregation(), fired.iter_mut().find(|(j, _)| *j == k)) {
            (Aggregation::Max, Some(entry)) => entry.1 = entry.1.max(w),
            _ => fired.push((k, w)),
        }
    }
    if fired.is_empty() {
        return None;
    }
    let piece = |&(k, h): &(usize, f64), x: f64| outputs[k].membership(x).min(h);
    let aggregated = |x: f64| match sys.aggregation() {
        Aggregation::Max => fired.iter().map(|p| piece(p, x)).fold(0.0, f64::max),
        Aggregation::Sum => fired.iter().map(|p| piece(p, x)).sum(),
    };
    // Each clipped set's edges as lines y = m·x + q: rise, top, fall (vertical edges have none).
    let mut xs = Vec::new();
    let mut lines = Vec::new();
    for &(k, h) in &fired {
        let [a, b, c, d] = outputs[k].corners();
        xs.extend([a, a + h * (b - a), d - h * (d - c), d]);
        let mut edges = vec![(0.0, h)];
        if b > a {
            edges.push((1.0 / (b - a), -a / (b - a)));
        }
        if d > c {
            edges.push((-1.0 / (d - c), d / (d - c)));
        }
        lines.push(edges);
    }
    for (p, lp) in lines.iter().enumerate() {
        for lq in &lines[p + 1..] {
            for &(m1, q1) in lp {
                for &(m2, q2) in lq {
                    if m1 != m2 {
                        xs.push((q2 - q1) / (m1 - m2));
                    }
                }
            }
        }
    }
    let [lo, hi] = sys.output().universe();
    xs.retain(|&x| x > lo && x < hi);
    xs.extend([lo, hi]);
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    let (mut area, mut moment) = (0.0, 0.0);
    for w in xs.windows(2) {
        let (l, r) = (w[0], w[1]);
        let (x1, x2) = (l + 0.25 * (r - l), l + 0.75 * (r - l));
        let (y1, y2) = (aggregated(x1), aggregated(x2));
        let (width, mid, y_mid) = (r - l, 0.5 * (l + r), 0.5 * (y1 + y2));
        // (Stretches a few ulps wide have no room for two samples; their moment term is negligible.)
        let slope = if x2 > x1 { (y2 - y1) / (x2 - x1) } else { 0.0 };
        area += width * y_mid;
        moment += width * (mid * y_mid + slope * width * width / 12.0);
    }
    (area > 0.0).then(|| moment / area)
}

#[test]
fn builtins_agree_with_brute_force() {
    for (name, text) in builtin_rule_bases() {
        for aggregation in [Aggregation::Max, Aggregation::Sum] {
            let mut raw: RawFuzzySystem = serde_yaml::from_str(text).unwrap();
            raw.aggregation = aggregation;
            let sys = FuzzySystem::new(raw).unwrap();
            // 110 steps over [0.5, 11.5]: every integer (set corner) and every tenth exactly, with the
            // edges, the points beyond, the corners and their ulp neighbours of both inputs.
            let grid: Vec<f64> = (0..=110).map(|i| (5 + i) as f64 / 10.0).collect();
            let (p0, p1) = (probes(&sys.inputs()[0], 0), probes(&sys.inputs()[1], 0));
            let mut worst = 0.0f64;
            for (xs, ys) in [(&grid, &grid), (&p0, &p1), (&grid, &p1), (&p0, &grid)] {
                for &x in xs.iter() {
                    for &y in ys.iter() {
                        if x.is_nan() || y.is_nan() {
                            // probes(_, 0) divides by its grid size: one NaN probe.
                            assert!(sys.eval2(x, y).is_nan());
                            continue;
                        }
                        let want = brute_force(&sys, [x, y]).unwrap();
                        let d = (sys.eval2(x, y) - want).abs();
                        assert!(d <= 1e-12, "{name} ({aggregation:?}) ({x}, {y}): {d:e}");
                        worst = worst.max(d);
                    }
                }
            }
            eprintln!("{name} ({aggregation:?}): max |eval2 - brute force| = {worst:.2e}");
        }
    }
}

#[test]
fn random_systems_agree_with_brute_force() {
    let mut rng = Rng(0x0dd_5eed);
    let (mut worst, mut count, mut systems, mut most_fired) = (0.0f64, 0, 0, 0);
    for case in 0..300 {
        let inputs: Vec<RawVariable> = (0..2)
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
        if case % 2 == 1 {
            r.aggregation = Aggregation::Sum;
        }
        let Ok(sys) = FuzzySystem::new(r) else {
            continue; // e.g. an all-zero table
        };
        systems += 1;
        let probe: Vec<Vec<f64>> = sys.inputs().iter().map(|v| probes(v, 12)).collect();
        for _ in 0..200 {
            // Mostly corners and grid points (exact breakpoints), some uniform.
            let x: [f64; 2] = [0, 1].map(|i| {
                let p = &probe[i];
                if rng.next() < 0.7 {
                    p[(rng.next() * p.len() as f64) as usize]
                } else {
                    let [lo, hi] = sys.inputs()[i].universe();
                    rng.range(lo, hi)
                }
            });
            let n_fired = {
                let on = |i: usize| {
                    let v = &sys.inputs()[i];
                    let [lo, hi] = v.universe();
                    let xc = x[i].clamp(lo, hi);
                    v.sets().iter().filter(|s| s.membership(xc) > 0.0).count()
                };
                on(0) * on(1)
            };
            most_fired = most_fired.max(n_fired);
            match (sys.infer(x), brute_force(&sys, x)) {
                (Outcome::Value(u), Some(want)) => {
                    let d = (u - want).abs();
                    assert!(d <= 1e-12, "case {case} {x:?}: {u} vs brute force {want}");
                    assert_eq!(sys.eval2(x[0], x[1]), u);
                    worst = worst.max(d);
                }
                (Outcome::NoRuleFired, None) => {}
                (got, want) => panic!("case {case} {x:?}: {got:?} vs brute force {want:?}"),
            }
            count += 1;
        }
    }
    assert!(systems >= 200, "only {systems} systems built");
    assert!(most_fired > 4, "never more than 4 rule premises on at once");
    eprintln!(
        "{systems} random systems, {count} points, up to {most_fired} premises on, \
         max |eval2 - brute force| = {worst:.2e}"
    );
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
    let (area, m) = envelope_moments::<MAX_SETS>(&[(a, 1.0), (b, 1.0)]);
    assert!(close(area, 1.75, 1e-14) && close(m / area, 1.5, 1e-14));
    // B clipped at 0.5: pieces meet at (1.5, 0.5); area 3/2, moment 17/8, centroid 17/12.
    let (area, m) = envelope_moments::<MAX_SETS>(&[(a, 1.0), (b, 0.5)]);
    assert!(close(area, 1.5, 1e-14), "{area}");
    assert!(close(m / area, 17.0 / 12.0, 1e-14), "{}", m / area);
    // B clipped at 0.8: its rise crosses A's fall at x = 1.5, not a corner of either piece.
    // Envelope = A + B - min(A, B), min(A, B) the triangle 1..2 of height 0.5 (area 1/4, centroid 1.5).
    let (area, m) = envelope_moments::<MAX_SETS>(&[(a, 1.0), (b, 0.8)]);
    let (ab, mb) = clipped_moments(&b, 0.8);
    let want_area = 1.0 + ab - 0.25;
    let want_m = 1.0 + mb - 0.25 * 1.5;
    assert!(close(area, want_area, 1e-14) && close(m, want_m, 1e-14));
    // Vertical edges: a rectangle [0, 0, 1, 1] and a right triangle [0, 0, 0, 3].
    let (area, m) = envelope_moments::<MAX_SETS>(&[([0.0, 0.0, 1.0, 1.0], 1.0)]);
    assert!(close(area, 1.0, 1e-15) && close(m / area, 0.5, 1e-15));
    let (area, m) = envelope_moments::<MAX_SETS>(&[([0.0, 0.0, 0.0, 3.0], 1.0)]);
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
        let (area, m) = envelope_moments::<MAX_SETS>(&pieces);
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

/// Pieces with vertical edges, shared corners and equal heights (corners on a half-unit grid, heights in
/// quarters): the envelope against a dense midpoint quadrature, which converges at O(h) across the jumps
/// of the vertical edges (tolerance 2e-4 relative). The first case is one an earlier x-sweep got wrong by
/// 0.5 % (area 2.5537 for 2.5662).
#[test]
fn envelope_with_vertical_edges_and_ties_matches_quadrature() {
    let mut cases: Vec<Vec<([f64; 4], f64)>> = vec![vec![
        ([0.5, 3.0, 3.5, 3.5], 0.6962828299150327),
        ([2.0, 2.0, 2.5, 2.5], 0.046124079220076296),
        ([2.5, 3.0, 3.0, 3.5], 0.25),
        ([0.0, 0.0, 1.0, 1.5], 1.0),
        ([0.0, 0.0, 0.0, 2.0], 0.9088357053295028),
    ]];
    let mut rng = Rng(0x0ed9_e5ed);
    for _ in 0..60 {
        let n = 2 + (rng.next() * 5.0) as usize;
        cases.push(
            (0..n)
                .map(|_| {
                    let mut k = [0.0; 4];
                    for v in &mut k {
                        *v = (rng.next() * 8.0).floor() * 0.5;
                    }
                    k.sort_by(f64::total_cmp);
                    if k[3] <= k[0] {
                        k[3] = k[0] + 0.5;
                    }
                    let h = if rng.next() < 0.5 {
                        (1.0 + (rng.next() * 4.0).floor()) * 0.25
                    } else {
                        rng.range(0.01, 1.0)
                    };
                    (k, h)
                })
                .collect(),
        );
    }
    for (case, pieces) in cases.iter().enumerate() {
        let (area, m) = envelope_moments::<MAX_SETS>(pieces);
        let (lo, hi) = (-0.5, 5.0);
        let steps = 400_000;
        let dx = (hi - lo) / steps as f64;
        let (mut qa, mut qm) = (0.0, 0.0);
        for s in 0..steps {
            let x = lo + (s as f64 + 0.5) * dx;
            let y = pieces
                .iter()
                .map(|(k, h)| membership(k, x).min(*h))
                .fold(0.0, f64::max);
            qa += y * dx;
            qm += x * y * dx;
        }
        assert!(
            close(area, qa, 2e-4 * qa),
            "case {case}: area {area} vs {qa}"
        );
        assert!(
            close(m / area, qm / qa, 2e-4 * qm / qa),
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
    assert_eq!(sys.eval2(0.5, 11.5), sys.eval2(1.0, 11.0));
}

#[test]
fn single_fully_fired_rule_gives_the_set_centre() {
    // At lattice points of the ADVISOR rule bases exactly one rule fires, at strength 1, and the output
    // is the centre of its (symmetric triangular) output set.
    for (name, text) in builtin_rule_bases() {
        let sys = FuzzySystem::builtin(name).unwrap();
        let raw: RawFuzzySystem = serde_yaml::from_str(text).unwrap();
        let RuleTable::Table(rows) = raw.rules else {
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
        let RuleTable::Table(rows) = raw.rules.clone() else {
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
fn no_rule_fired_and_bad_inputs() {
    // Rules only for (low, low): at (1, 1) nothing fires.
    let sys = FuzzySystem::new(raw(
        vec![two_shoulders("x"), two_shoulders("y")],
        var("u", 2.0, 6.0, vec![set(Shape::Triangle, &[2.0, 3.0, 4.0])]),
        table(&[&[1, 0], &[0, 0]]),
    ))
    .unwrap();
    assert_eq!(sys.rule_count(), 1);
    assert_eq!(sys.infer([1.0, 1.0]), Outcome::NoRuleFired);
    assert_eq!(sys.eval2(1.0, 1.0), 4.0, "midpoint of the output universe");
    assert!(close(sys.eval2(0.0, 0.0), 3.0, 1e-15));
    assert!(sys.eval2(f64::NAN, 0.0).is_nan());
    assert!(sys.eval2(0.0, f64::NAN).is_nan());
    assert_eq!(sys.infer([f64::NAN, 0.0]), Outcome::BadInput);
    let builtin = FuzzySystem::builtin("fuzzy_efficiency").unwrap();
    assert!(builtin.eval2(f64::NAN, 3.0).is_nan() && builtin.eval2(3.0, f64::NAN).is_nan());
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
    r.rules = table(&[&[1, 1, 2], &[1, 2, 4], &[2, 3, 3]]);
    let e = err(r);
    assert_eq!(e.field, "rules[1][2]");
    assert!(
        e.message.contains("1..=3") && e.message.contains("got 4"),
        "{e}"
    );
    let mut r = good();
    r.rules = table(&[&[1, 1, 2], &[1, 2, 3], &[-1, 3, 3]]);
    assert_eq!(err(r).field, "rules[2][0]");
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
    r.rules = table(&[&[1, 1], &[1, 2], &[2, 3]]);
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
    r.rules = table(&[&[1, 1, 2], &[1, 2, 3]]);
    let e = err(r);
    assert_eq!(e.field, "rules");
    assert!(
        e.message
            .contains("3 entries, one per set of input 0 `x`, got 2"),
        "{e}"
    );
    let mut r = good();
    r.rules = table(&[&[1, 1, 2], &[1, 2, 3, 3], &[2, 3, 3]]);
    let e = err(r);
    assert_eq!(e.field, "rules[1]");
    assert!(e.message.contains("input 1 `y`, got 4"), "{e}");
    let mut r = good();
    r.rules = RuleTable::Table(vec![
        RuleTable::Cell(1),
        RuleTable::Cell(2),
        RuleTable::Cell(3),
    ]);
    assert_eq!(err(r).field, "rules[0]");
    let mut r = good();
    r.rules = RuleTable::Cell(1);
    assert_eq!(err(r).field, "rules");
    let mut r = good();
    r.rules = RuleTable::Table(vec![
        table(&[&[1], &[1], &[1]]),
        table(&[&[1], &[1], &[1]]),
        table(&[&[1], &[1], &[1]]),
    ]);
    let e = err(r);
    assert_eq!(e.field, "rules[0][0]");
    assert!(e.message.contains("got a list"), "{e}");
    let mut r = good();
    r.rules = table(&[&[0, 0, 0], &[0, 0, 0], &[0, 0, 0]]);
    assert_eq!(err(r).field, "rules");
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
            "exactly 2 inputs, got 1",
        ),
        (
            Box::new(|r| r.inputs.push(three_sets("z"))),
            "inputs",
            "exactly 2 inputs, got 3",
        ),
        (Box::new(|r| r.header.version = 2), "version", "must be 1"),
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
    // The rule-list form is gone: refused as an unknown key.
    let listed = text.replacen("\nrules:", "\nrule_list: []\nrules:", 1);
    let e = FuzzySystem::from_yaml(&listed, "eff.yaml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("rule_list"), "{e}");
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
            let x = [rng.range(0.0, 12.0), rng.range(0.0, 12.0)];
            let Outcome::Value(u) = sys.infer(x) else {
                panic!("{name} {x:?}: no rule fired")
            };
            assert!((0.0..=12.0).contains(&u));
            assert_eq!(sys.eval2(x[0], x[1]), u);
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

/// The index lists, at every probe of every variable (corners, their ulp neighbours, a grid, beyond the
/// universe), exactly the sets with μ > 0 there, and μ within a few ulps of the membership function.
#[test]
fn on_index_lists_exactly_the_sets_that_are_on() {
    let mut rng = Rng(0x1de_a5ed);
    let mut variables: Vec<Variable> = builtin_rule_bases()
        .iter()
        .flat_map(|(name, _)| FuzzySystem::builtin(name).unwrap().inputs().clone())
        .collect();
    for i in 0..200 {
        let (n, extra) = (1 + i % 7, i % 4);
        variables.push(variable(random_input(&mut rng, "x", n, extra), true).unwrap());
    }
    let mut checked = 0;
    for v in &variables {
        let index = super::index::OnIndex::new(v);
        let [lo, hi] = v.universe();
        for x in probes(v, 40) {
            let x = x.clamp(lo, hi);
            let want: Vec<(usize, f64)> = v
                .sets()
                .iter()
                .enumerate()
                .map(|(k, s)| (k, s.membership(x)))
                .filter(|&(_, m)| m > 0.0)
                .collect();
            let got: Vec<(usize, f64)> = index
                .on(x)
                .iter()
                .map(|t| (t.set as usize, t.mu(x)))
                .collect();
            assert_eq!(
                got.iter().map(|g| g.0).collect::<Vec<_>>(),
                want.iter().map(|w| w.0).collect::<Vec<_>>(),
                "sets on at {x} in {v:?}"
            );
            for ((_, g), (_, w)) in got.iter().zip(&want) {
                assert!((g - w).abs() <= 4.0 * f64::EPSILON, "μ {g} != {w} at {x}");
            }
            checked += 1;
        }
    }
    assert!(checked > 10_000, "{checked}");
}
