//! Sound test of whether the union of a simplex's vertex balls covers the simplex (a triangle
//! or a tetrahedron in R^3; balls centred at the simplex's vertices, unequal radii).
//!
//! **Exact criterion.** With `pow_i(p) = |p - c_i|^2 - r_i^2`, the simplex `T` is covered by the
//! open balls iff `f(p) = min_i pow_i(p) < 0` on all of `T`. The power cells cut `T` into convex
//! pieces on each of which `f` is one convex `pow_i`, so the maximum of `f` over `T` is reached
//! at a vertex of some piece: a point of a face `S` of `T` (vertex, edge, triangle, the
//! tetrahedron itself) where `|S|` balls `Q` have equal power and their `|S| - 1` radical planes
//! meet `S` in that one point (a system of full rank: the differences `pow_q0 - pow_qa` of the
//! balls active at a piece's vertex span its rank, and `m` independent ones share one `q0`).
//! We enumerate every such candidate (for a tetrahedron: 4 vertices, 6 edges x 6 ball pairs,
//! 4 triangles x 4 ball triples, 1 power centre) and require `f < 0` at each; a system of
//! lower rank has no such point and is skipped.
//!
//! **Floating point: outward-rounded intervals** ([`crate::geometry::interval`]), as the
//! slice method's covered-triangle test. Every quantity is an interval that holds its exact
//! value, and every decision that leads to *covered* is certain: a constraint skipped as
//! never zero on a face has a certain strict sign at all of the face's vertices; a candidate
//! skipped as outside its face has a barycentric coordinate certainly below 0 or a sum
//! certainly above 1; a kept candidate's enclosure (clamped to the face's coordinate range,
//! where the candidate lies if it matters) must lie certainly inside one ball. A face that one
//! ball certainly holds (all its vertices) is covered whole (the power is convex) and its
//! systems are skipped. A system whose determinant's interval holds 0 may be singular (no
//! candidate) or not (a candidate somewhere on the face): it is skipped, and the balls `q0` and
//! `qa` of its constraint smallest on the face are merged in the argument. With `f''` the
//! minimum without `qa`, `f <= f'' <= f + w` on the face (`w` the constraint's largest size
//! there), and `f''` takes its largest value at its own candidates, which are candidates here
//! too (checked, or skipped in turn, one ball fewer each time, so at most `k - 1` times). So the
//! test passes only when every checked bound is below `-(k - 1) w_max`: for exact ties (grids,
//! symmetric simplices) `w_max` is a rounding error, for a near-singular system between
//! general balls it is large and the simplex is *not covered* (sound, at some cost in
//! tightness for slivers). There is no other margin: the exact criterion, decided or refused.
//! A ball of radius `<= 0` (a free sample), a coordinate that is not finite or an overflow
//! makes the simplex not covered (before issue 13's third pass this test had margins, `1e-5
//! D^2` on `f` and a determinant guard of `1e-6`, whose mutants could only be argued under
//! conditions).

use crate::geometry::interval::Interval;

/// An enclosure of `pow(p) = |p - c|^2 - r^2` for every `p` of the box `p`, with `r2` an
/// enclosure of `r^2`.
fn power(p: &[Interval; 3], c: &[f64; 3], r2: Interval) -> Interval {
    let pt = Interval::point;
    (p[0] - pt(c[0])).sqr() + (p[1] - pt(c[1])).sqr() + (p[2] - pt(c[2])).sqr() - r2
}

/// Whether the union of the open balls `(xs[i], rs[i])` certainly covers the simplex with
/// vertices `xs` (3 or 4 points). `false` when unsure.
pub fn simplex_covered(xs: &[[f64; 3]], rs: &[f64]) -> bool {
    let k = xs.len();
    debug_assert!(k == 3 || k == 4);
    debug_assert_eq!(rs.len(), k);
    if rs.iter().any(|&r| !r.is_finite() || r <= 0.0) || xs.iter().flatten().any(|c| !c.is_finite())
    {
        return false;
    }
    // A simplex of coincident points is refused (no caller builds one).
    if (1..k).all(|i| xs[i] == xs[0]) {
        return false;
    }
    let pt = Interval::point;
    let mut r2 = [pt(0.0); 4];
    let mut corners = [[pt(0.0); 3]; 4];
    for l in 0..k {
        r2[l] = pt(rs[l]).sqr();
        corners[l] = xs[l].map(pt);
    }
    // pow[i][l]: an enclosure of pow_i at vertex l (`|x_l - x_i|^2` once per pair; 0 at the
    // ball's own centre).
    let mut pow = [[pt(0.0); 4]; 4];
    for i in 0..k {
        pow[i][i] = -r2[i];
        for l in (i + 1)..k {
            let d2 = power(&corners[l], &xs[i], pt(0.0));
            pow[i][l] = d2 - r2[i];
            pow[l][i] = d2 - r2[l];
            // Overflow (coordinates near f64::MAX) certifies nothing.
            if [pow[i][l], pow[l][i]]
                .iter()
                .any(|v| v.lo.is_nan() || v.hi.is_nan())
            {
                return false;
            }
        }
    }
    // A certain upper bound of `f` on the face of vertex mask `s` from one ball (a power is
    // convex, so its largest value on the face is at a vertex); below 0 when that ball holds
    // the face.
    let one_ball = |s: u32| {
        (0..k)
            .map(|i| {
                (0..k)
                    .filter(|&l| s >> l & 1 == 1)
                    .map(|l| pow[i][l].hi)
                    .fold(f64::NEG_INFINITY, f64::max)
            })
            .fold(f64::INFINITY, f64::min)
    };
    let full = (1u32 << k) - 1;
    if one_ball(full) < 0.0 {
        return true;
    }
    // g[i][j][l] (i < j): an enclosure of `pow_i - pow_j` at vertex l, affine in the point.
    let mut g = [[[pt(0.0); 4]; 4]; 4];
    for i in 0..k {
        for j in (i + 1)..k {
            for l in 0..k {
                g[i][j][l] = pow[i][l] - pow[j][l];
                if g[i][j][l].lo.is_nan() || g[i][j][l].hi.is_nan() {
                    return false;
                }
            }
        }
    }
    // `fmax`: the largest certain upper bound of `f` over the candidates checked (vertices
    // first: each lies in its own ball) and the faces one ball holds. `flat`: the largest
    // `|pow_q0 - pow_qa|` on a face over the systems skipped as possibly singular (below).
    let mut fmax = (0..k)
        .map(|l| one_ball(1 << l))
        .fold(f64::NEG_INFINITY, f64::max);
    let mut flat: f64 = 0.0;
    // The members of a vertex mask, in increasing order.
    let members = |mask: u32| {
        let mut out = [0usize; 4];
        for (n, i) in (0..k).filter(|&i| mask >> i & 1 == 1).enumerate() {
            out[n] = i;
        }
        out
    };
    // Faces S (size m + 1 >= 2) of the simplex and ball sets Q of the same size.
    for size in 2..=k {
        if fmax >= 0.0 {
            return false;
        }
        let m = size - 1;
        let masks = (1..=full).filter(|mask: &u32| mask.count_ones() as usize == size);
        for smask in masks.clone() {
            let held = one_ball(smask);
            if held < 0.0 {
                fmax = fmax.max(held);
                continue;
            }
            let s = members(smask);
            let x0 = &corners[s[0]];
            let mut dirs = [[pt(0.0); 3]; 3];
            for l in 0..m {
                dirs[l] = [0, 1, 2].map(|e| pt(xs[s[l + 1]][e]) - pt(xs[s[0]][e]));
            }
            for qmask in masks.clone() {
                let q = members(qmask);
                // g_a(x0 + sum_l lambda_l dir_l) = g0[a] + sum_l mat[a][l] lambda_l, where
                // g_a = pow_q0 - pow_qa (affine, so mat[a][l] = g_a(x_l+1) - g_a(x0)).
                let mut mat = [[pt(0.0); 3]; 3];
                let mut g0 = [pt(0.0); 3];
                let mut never_zero = false;
                let mut smallest = f64::INFINITY;
                for a in 0..m {
                    let at = &g[q[0]][q[a + 1]];
                    g0[a] = at[s[0]];
                    for l in 0..m {
                        mat[a][l] = at[s[l + 1]] - g0[a];
                    }
                    // g_a is affine on S: no zero on S when it has one certain strict sign at
                    // all of S's vertices.
                    let vals = s[..size].iter().map(|&l| at[l]);
                    if vals.clone().all(|v| v.certainly_positive())
                        || vals.clone().all(|v| v.certainly_negative())
                    {
                        never_zero = true;
                    }
                    let size_a = vals.map(|v| v.lo.abs().max(v.hi.abs())).fold(0.0, f64::max);
                    smallest = smallest.min(size_a);
                }
                if never_zero {
                    continue;
                }
                let Some(lambda) = solve(&mat, &g0, m) else {
                    // The determinant may be 0. Merge the balls q0 and qa of the constraint
                    // smallest on S: with f'' the minimum without qa, f <= f'' <= f + |g_a| on
                    // S, and f'' takes its largest value on S at its own candidates, which are
                    // also candidates here (checked into fmax, or skipped in turn, one ball
                    // fewer each time). So max f on S <= fmax + (k - 1) flat: the end checks it.
                    flat = flat.max(smallest);
                    continue;
                };
                let sum = lambda[..m].iter().fold(pt(0.0), |acc, &l| acc + l);
                if lambda[..m].iter().any(|l| l.certainly_negative()) || sum.lo > 1.0 {
                    continue;
                }
                // Where the candidate lies if it is in S: each coordinate in [0, 1] (one
                // certainly above 1 puts it outside).
                let unit = Interval { lo: 0.0, hi: 1.0 };
                let mut p = *x0;
                let mut outside = false;
                for l in 0..m {
                    let Some(w) = lambda[l].intersect(unit) else {
                        outside = true;
                        break;
                    };
                    for e in 0..3 {
                        p[e] = p[e] + w * dirs[l][e];
                    }
                }
                if outside {
                    continue;
                }
                // An upper bound of f there: the power of the first ball (q0 first, whose
                // power is f at a piece's vertex) that certainly holds the box.
                let order = std::iter::once(q[0]).chain((0..k).filter(|&i| i != q[0]));
                let Some(f) = order
                    .map(|i| power(&p, &xs[i], r2[i]).hi)
                    .find(|&f| f < 0.0)
                else {
                    return false;
                };
                fmax = fmax.max(f);
            }
        }
    }
    // Both are certain bounds; the product is rounded up.
    let budget = ((k - 1) as f64 * flat) * (1.0 + 4.0 * f64::EPSILON);
    fmax < -budget
}

/// Solves `mat * lambda = -g0` (size `m <= 3`) by Cramer's rule in intervals: each result
/// holds the exact solution of every system within the enclosures; `None` when the
/// determinant's interval may hold 0.
fn solve(mat: &[[Interval; 3]; 3], g0: &[Interval; 3], m: usize) -> Option<[Interval; 3]> {
    let b = [-g0[0], -g0[1], -g0[2]];
    let zero = Interval::point(0.0);
    let det2 = |a: Interval, b: Interval, c: Interval, d: Interval| a * d - b * c;
    match m {
        1 => Some([b[0].checked_div(mat[0][0])?, zero, zero]),
        2 => {
            let d = det2(mat[0][0], mat[0][1], mat[1][0], mat[1][1]);
            Some([
                det2(b[0], mat[0][1], b[1], mat[1][1]).checked_div(d)?,
                det2(mat[0][0], b[0], mat[1][0], b[1]).checked_div(d)?,
                zero,
            ])
        }
        3 => {
            let det3 = |a: &[[Interval; 3]; 3]| {
                a[0][0] * det2(a[1][1], a[1][2], a[2][1], a[2][2])
                    - a[0][1] * det2(a[1][0], a[1][2], a[2][0], a[2][2])
                    + a[0][2] * det2(a[1][0], a[1][1], a[2][0], a[2][1])
            };
            let d = det3(mat);
            let mut out = [zero; 3];
            for (col, o) in out.iter_mut().enumerate() {
                let mut a = *mat;
                for row in 0..3 {
                    a[row][col] = b[row];
                }
                *o = det3(&a).checked_div(d)?;
            }
            Some(out)
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sub(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    }
    fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }
    fn norm2(a: &[f64; 3]) -> f64 {
        dot(a, a)
    }
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Points spread over the simplex: vertices, edge points, Dirichlet samples.
    fn probe_points(xs: &[[f64; 3]], rng: &mut ChaCha8Rng, count: usize) -> Vec<[f64; 3]> {
        let k = xs.len();
        let mut out = xs.to_vec();
        for i in 0..k {
            for j in (i + 1)..k {
                for s in 1..40 {
                    let t = s as f64 / 40.0;
                    out.push(std::array::from_fn(|c| xs[i][c] * (1.0 - t) + xs[j][c] * t));
                }
            }
        }
        for _ in 0..count {
            let w: Vec<f64> = (0..k)
                .map(|_| -rng.random::<f64>().max(1e-300).ln())
                .collect();
            let s: f64 = w.iter().sum();
            out.push(std::array::from_fn(|c| {
                (0..k).map(|i| w[i] / s * xs[i][c]).sum::<f64>()
            }));
        }
        out
    }

    fn covered_at(p: &[f64; 3], xs: &[[f64; 3]], rs: &[f64]) -> bool {
        xs.iter()
            .zip(rs)
            .any(|(x, r)| norm2(&sub(p, x)).sqrt() < *r)
    }

    #[test]
    fn a_free_vertex_is_never_covered() {
        let xs = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        assert!(!simplex_covered(&xs, &[0.0, 10.0, 10.0, 10.0]));
        assert!(simplex_covered(&xs, &[10.0, 10.0, 10.0, 10.0]));
        assert!(!simplex_covered(&xs[..3], &[5.0, 0.0, 5.0]));
    }

    #[test]
    fn degenerate_simplices_are_not_covered() {
        let p = [1.0, 2.0, 3.0];
        assert!(!simplex_covered(&[p, p, p, p], &[1.0; 4]));
        // Flat tetrahedron: the power centre system is singular, so unsure: not covered.
        let xs = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
        ];
        assert!(!simplex_covered(&xs, &[0.8; 4]));
        // ... unless one ball holds every vertex.
        assert!(simplex_covered(&xs, &[1.5, 0.1, 0.1, 0.1]));
        // Lifted slightly, the same square of radius-0.8 balls is covered.
        let xs = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.2],
        ];
        assert!(simplex_covered(&xs, &[0.8; 4]));
    }

    #[test]
    fn equal_radii_match_the_circumradius() {
        // Regular tetrahedron with circumradius R = sqrt(3/8) * a, circumcentre inside.
        let xs = [
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        ];
        let circ = 3f64.sqrt();
        assert!(simplex_covered(&xs, &[circ * 1.001; 4]));
        assert!(!simplex_covered(&xs, &[circ * 0.999; 4]));
        // Face: equilateral triangle with circumradius |face centre - vertex|.
        let centre = [1.0 / 3.0, 1.0 / 3.0, -1.0 / 3.0];
        let rf = norm2(&sub(&xs[0], &centre)).sqrt();
        assert!(simplex_covered(&xs[..3], &[rf * 1.001; 3]));
        assert!(!simplex_covered(&xs[..3], &[rf * 0.999; 3]));
    }

    #[test]
    fn covered_claims_hold_on_random_simplices() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut claims = 0;
        for trial in 0..3000 {
            let k = if trial % 2 == 0 { 4 } else { 3 };
            let xs: Vec<[f64; 3]> = (0..k)
                .map(|_| std::array::from_fn(|_| rng.random::<f64>() * 2.0 - 1.0))
                .collect();
            // Radii around the covering threshold, unequal.
            let base = 0.4 + rng.random::<f64>() * 1.2;
            let rs: Vec<f64> = (0..k).map(|_| base * (0.5 + rng.random::<f64>())).collect();
            if simplex_covered(&xs, &rs) {
                claims += 1;
                for p in probe_points(&xs, &mut rng, 3000) {
                    assert!(
                        covered_at(&p, &xs, &rs),
                        "trial {trial}: {p:?} uncovered in {xs:?} {rs:?}"
                    );
                }
            }
        }
        assert!(claims > 300, "only {claims} covered claims: test too weak");
    }

    #[test]
    fn covered_claims_hold_on_grid_simplices() {
        // Integer grid vertices and a few radii: exact ties, parallel radical planes.
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        let mut claims = 0;
        for trial in 0..4000 {
            let k = if trial % 2 == 0 { 4 } else { 3 };
            let xs: Vec<[f64; 3]> = (0..k)
                .map(|_| std::array::from_fn(|_| rng.random_range(0..3) as f64))
                .collect();
            let rs: Vec<f64> = (0..k)
                .map(|_| [0.8, 1.0, 1.2, 1.5][rng.random_range(0..4)])
                .collect();
            if simplex_covered(&xs, &rs) {
                claims += 1;
                for p in probe_points(&xs, &mut rng, 500) {
                    assert!(
                        covered_at(&p, &xs, &rs),
                        "trial {trial}: {p:?} uncovered in {xs:?} {rs:?}"
                    );
                }
            }
        }
        assert!(claims > 200, "only {claims} covered claims: test too weak");
    }

    #[test]
    fn not_far_from_tight() {
        // When brute force finds ample coverage (every probe point inside a ball by 5% of the
        // longest edge), the test should usually agree.
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let (mut ample, mut agreed) = (0, 0);
        for _ in 0..1000 {
            let xs: Vec<[f64; 3]> = (0..4)
                .map(|_| std::array::from_fn(|_| rng.random::<f64>()))
                .collect();
            let rs: Vec<f64> = (0..4).map(|_| 0.4 + rng.random::<f64>() * 0.8).collect();
            let big: Vec<f64> = rs.iter().map(|r| r - 0.05).collect();
            if probe_points(&xs, &mut rng, 2000)
                .iter()
                .all(|p| covered_at(p, &xs, &big))
            {
                ample += 1;
                if simplex_covered(&xs, &rs) {
                    agreed += 1;
                }
            }
        }
        assert!(
            ample > 50 && agreed as f64 > 0.97 * ample as f64,
            "{agreed} / {ample}"
        );
    }
}
