//! Exact centroid geometry: output sets clipped in closed form, pairwise intersections tabulated as
//! piecewise polynomials in the clip height, inclusion–exclusion for two or three fired sets, and the
//! upper-envelope sweep for more.

use super::FuzzySet;

/// An output set's corners, the widths of its edges (`rise` = b − a, `fall` = d − c: at height y the set's
/// region spans `[a + y·rise, d − y·fall]`) and their slopes (1/rise and 1/fall; unused when an edge is
/// vertical).
///
/// Clipped at h, the set's area is `h·(area1 + h·area2)` and its moment `h·(moment1 + h·(moment2 +
/// h·moment3))`: ∫₀ʰ (U − L) dy and ∫₀ʰ (U² − L²)/2 dy with L = a + y·rise, U = d − y·fall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct OutputShape {
    pub(super) corners: [f64; 4],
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
    pub(super) fn new(set: &FuzzySet) -> Self {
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
    pub(super) fn clipped_moments(&self, h: f64) -> (f64, f64) {
        (
            h * (self.area1 + h * self.area2),
            h * (self.moment1 + h * (self.moment2 + h * self.moment3)),
        )
    }
}

/// Area and first moment ∫x·y dx of the straight segment from `(x0, y0)` to `(x1, y1)` down to y = 0.
#[cfg(test)]
pub(super) fn segment_moments(x0: f64, y0: f64, x1: f64, y1: f64) -> (f64, f64) {
    let w = x1 - x0;
    (
        0.5 * w * (y0 + y1),
        w * (x0 * (2.0 * y0 + y1) + x1 * (y0 + 2.0 * y1)) / 6.0,
    )
}

/// Corners `[a, b', c', d]` of a trapezoid clipped at height `h` (μ = h on `[b', c']`).
#[inline]
pub(super) fn clipped_corners(k: &[f64; 4], h: f64) -> [f64; 4] {
    let [a, b, c, d] = *k;
    [a, a + h * (b - a), d - h * (d - c), d]
}

/// Area and first moment of one trapezoid clipped at height `h`, in closed form (the reference's form of
/// [`OutputShape::clipped_moments`]).
#[cfg(test)]
pub(super) fn clipped_moments(k: &[f64; 4], h: f64) -> (f64, f64) {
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
pub(super) struct PairTables {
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
    pub(super) fn new(shapes: &[OutputShape]) -> Option<Self> {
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
    pub(super) fn moments(&self, p: u8, q: u8, h: f64) -> (f64, f64) {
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
pub(super) fn union2(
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
pub(super) fn union3(
    shapes: &[OutputShape],
    p: (u8, f64),
    q: (u8, f64),
    r: (u8, f64),
) -> (f64, f64) {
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
pub(super) fn envelope<const P: usize, const E: usize>(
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
