//! Sound test of whether the union of a simplex's vertex balls covers the simplex (a triangle
//! or a tetrahedron in R^3; balls centred at the simplex's vertices, unequal radii).
//!
//! **Exact criterion.** With `pow_i(p) = |p - c_i|^2 - r_i^2`, the simplex `T` is covered by the
//! open balls iff `f(p) = min_i pow_i(p) < 0` on all of `T`. The power cells cut `T` into convex
//! pieces on each of which `f` is one convex `pow_i`, so the maximum of `f` over `T` is reached
//! at a vertex of some piece: a point of a face `S` of `T` (vertex, edge, triangle, the
//! tetrahedron itself) where `|S|` balls have equal power (`|S| - 1` radical planes meet `S`).
//! We enumerate every such candidate (for a tetrahedron: 4 vertices, 6 edges x 6 ball pairs,
//! 4 triangles x 4 ball triples, 1 power centre) and require `f < -eta` at each.
//!
//! **Floating point, biased to "not covered".** Each candidate solves an `m x m` system
//! (`m <= 3`) whose entries are bounded by `2 D^2` (`D` = longest edge). A system whose
//! determinant is below `1e-6 (2 D^2)^m` is called unsure and the simplex *not covered*; for the
//! others the computed candidate lies within about `1e-6 D` of the exact one, so `f` there
//! differs by at most about `2e-6 D^2`, well inside the margin `eta = 1e-5 D^2` (plus
//! `1e-12 r_max^2` for the rounding of the squared radii, which amounts to perturbing each radius
//! by far less than the scene tolerance the caller already subtracted). Candidates are kept when
//! they are within `1e-5` (barycentric) of their face, so none is lost to rounding; keeping a
//! few outside points only makes the test stricter. A ball of radius `<= 0` (a free sample)
//! makes the simplex not covered (its centre, a vertex, is not covered).
//!
//! A singular system is skipped only when one of its constraints `pow_q0 - pow_qa` is within
//! `eta / 8` of zero on the whole face: the balls `q0` and `qa` then act as one ball there, the
//! points that bound their joint piece are other candidates, and by convexity `f` at the
//! skipped point exceeds the largest of those by at most `eta / 4` (at most three such steps,
//! one per dimension, so the total stays below `eta`). Any other singular system is unsure.
//! Flat tetrahedra (slivers) are therefore usually *not covered* unless one ball holds all
//! four vertices: sound, at some cost in tightness.

/// Margin factor on `D^2` (see the module documentation).
const ETA: f64 = 1e-5;
/// Relative determinant below which a candidate system is unsure.
const THETA: f64 = 1e-6;
/// Barycentric slack for keeping candidates.
const SLACK: f64 = 1e-5;

fn sub(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn norm2(a: &[f64; 3]) -> f64 {
    dot(a, a)
}

/// Whether the union of the open balls `(xs[i], rs[i])` certainly covers the simplex with
/// vertices `xs` (3 or 4 points). `false` when unsure.
pub fn simplex_covered(xs: &[[f64; 3]], rs: &[f64]) -> bool {
    let k = xs.len();
    debug_assert!(k == 3 || k == 4);
    debug_assert_eq!(rs.len(), k);
    if rs.iter().any(|&r| r.is_nan() || r <= 0.0) {
        return false;
    }
    let mut d2: f64 = 0.0;
    for i in 0..k {
        for j in (i + 1)..k {
            d2 = d2.max(norm2(&sub(&xs[i], &xs[j])));
        }
    }
    if d2 <= 0.0 || !d2.is_finite() {
        return false;
    }
    let rmax2 = rs.iter().map(|r| r * r).fold(0.0, f64::max);
    let eta = ETA * d2 + 1e-12 * rmax2;
    let f = |p: &[f64; 3]| -> f64 {
        (0..k)
            .map(|i| norm2(&sub(p, &xs[i])) - rs[i] * rs[i])
            .fold(f64::INFINITY, f64::min)
    };
    // One ball containing every vertex (with margin) contains the simplex.
    if (0..k).any(|i| (0..k).all(|l| norm2(&sub(&xs[l], &xs[i])) < rs[i] * rs[i] - eta)) {
        return true;
    }
    // Vertices.
    if xs.iter().any(|x| f(x) >= -eta) {
        return false;
    }
    let scale = 2.0 * d2;
    let err = 1e-9 * d2 + 1e-12 * rmax2;
    // Faces S (size m + 1 >= 2) of the simplex and ball sets Q of the same size.
    let subsets = |size: usize| -> Vec<Vec<usize>> {
        (0u32..(1 << k))
            .filter(|m| m.count_ones() as usize == size)
            .map(|m| (0..k).filter(|&i| m & (1 << i) != 0).collect())
            .collect()
    };
    for size in 2..=k {
        let m = size - 1;
        let faces = subsets(size);
        for s in &faces {
            let x0 = &xs[s[0]];
            let dirs: Vec<[f64; 3]> = s[1..].iter().map(|&l| sub(&xs[l], x0)).collect();
            for q in &faces {
                let c0 = &xs[q[0]];
                // g_a(x0 + sum_l lambda_l dir_l) = g0[a] + sum_l mat[a][l] lambda_l, where
                // g_a = pow_q0 - pow_qa (affine).
                let mut mat = [[0.0; 3]; 3];
                let mut g0 = [0.0; 3];
                let mut never_zero = false;
                for a in 0..m {
                    let ca = &xs[q[a + 1]];
                    let grad = sub(ca, c0); // d/dp (pow_q0 - pow_qa) = 2 (ca - c0)
                    g0[a] = norm2(&sub(x0, c0)) - norm2(&sub(x0, ca)) - rs[q[0]] * rs[q[0]]
                        + rs[q[a + 1]] * rs[q[a + 1]];
                    let mut lo = g0[a];
                    let mut hi = g0[a];
                    for l in 0..m {
                        mat[a][l] = 2.0 * dot(&grad, &dirs[l]);
                        let g = g0[a] + mat[a][l];
                        lo = lo.min(g);
                        hi = hi.max(g);
                    }
                    // g_a is affine on S: no zero on S when it keeps one strict sign at its
                    // vertices.
                    if lo > err || hi < -err {
                        never_zero = true;
                    }
                }
                if never_zero {
                    continue;
                }
                let Some(lambda) = solve(&mat, &g0, m, THETA * scale.powi(m as i32)) else {
                    // A constraint that is (nearly) zero on all of S makes the system singular
                    // but the candidate redundant: the pieces it would bound are bounded by other
                    // candidates, and convexity bounds `f` there within eta / 4.
                    let flat = (0..m).any(|a| {
                        std::iter::once(g0[a])
                            .chain((0..m).map(|l| g0[a] + mat[a][l]))
                            .all(|g| g.abs() <= eta / 8.0)
                    });
                    if flat {
                        continue;
                    }
                    return false;
                };
                let sum: f64 = lambda[..m].iter().sum();
                if lambda[..m].iter().any(|&l| l < -SLACK) || sum > 1.0 + SLACK {
                    continue;
                }
                let mut p = *x0;
                for l in 0..m {
                    for (c, pc) in p.iter_mut().enumerate() {
                        *pc += lambda[l] * dirs[l][c];
                    }
                }
                if f(&p) >= -eta {
                    return false;
                }
            }
        }
    }
    true
}

/// Solves `mat * lambda = -g0` (size `m <= 3`) by Cramer's rule; `None` when
/// `|det| < min_det`.
fn solve(mat: &[[f64; 3]; 3], g0: &[f64; 3], m: usize, min_det: f64) -> Option<[f64; 3]> {
    let b = [-g0[0], -g0[1], -g0[2]];
    match m {
        1 => {
            let d = mat[0][0];
            (d.abs() >= min_det).then(|| [b[0] / d, 0.0, 0.0])
        }
        2 => {
            let d = mat[0][0] * mat[1][1] - mat[0][1] * mat[1][0];
            if d.abs() < min_det {
                return None;
            }
            Some([
                (b[0] * mat[1][1] - mat[0][1] * b[1]) / d,
                (mat[0][0] * b[1] - b[0] * mat[1][0]) / d,
                0.0,
            ])
        }
        3 => {
            let det3 = |a: &[[f64; 3]; 3]| {
                a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
                    - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
                    + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
            };
            let d = det3(mat);
            if d.abs() < min_det {
                return None;
            }
            let mut out = [0.0; 3];
            for (col, o) in out.iter_mut().enumerate() {
                let mut a = *mat;
                for row in 0..3 {
                    a[row][col] = b[row];
                }
                *o = det3(&a) / d;
            }
            Some(out)
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    //! `163:9 delete match arm 1 in solve` (issue 13) only costs tightness: every edge system
    //! becomes unsolvable, so the test returns `false` unless each ball pair is either of
    //! one strict sign on the edge or flat (within `eta / 8`) on it. Then with `j` the lowest
    //! power at one end, `pow_j - eta / 8 <= f <= pow_j` on the whole edge and `pow_j` is convex,
    //! so `f < -eta + eta / 8` on every edge (the vertices have `f < -eta`), and the triangle
    //! and tetrahedron candidates are tested as before: no uncovered simplex is called
    //! covered. The soundness suite catches it anyway, by its count of covered claims.
    use super::*;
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
