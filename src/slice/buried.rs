//! Obstacle discs that the volume bounds may leave out: those certainly buried in the union of
//! the others once every disc is grown by the object's smallest radius.
//!
//! **Why a buried obstacle can go.** For object disc `i` at orientation `psi`, the collision
//! discs are `B(X_j, R_j) ⊕ B(-Rot(psi) Y_i, g)` with growth `g = r_i` (plus the volume's
//! rotation margin and `tol` on the lower side, minus them on the upper side). A Minkowski sum
//! distributes over unions, so if `B(X_j, R + g0)` lies in the union of the other discs
//! `B(X_k, R + g0)`, then for every `g >= g0`, every `i` and every `psi` the collision disc of
//! `(i, j)` lies in the union of those of `(i, k)`: the union, and so both volume bounds, do not
//! change without it. The lower bound grows every disc by at least `g0 = min_i r_i`. The upper
//! bound may drop any disc (a smaller union only raises it), so the same reduction serves both.
//! Discs are removed one at a time, each certified against the discs still present, so the
//! union of what is left is the union of all.
//!
//! **The certificate** (equal radii `rho = R + g0`, so the union's cover question is one of
//! Euclidean distance). `B(X_j, rho)` lies in the union of the other discs if every point of
//! the Voronoi cell of `j` is within `rho` of another centre (points outside the cell are closer
//! to another centre than to `X_j`). For a bounded cell (`j` not on the convex hull), split it by
//! the nearest other centre `n`: each piece is convex and the distance to `X_n` is convex, so
//! its maximum lies at a vertex. The vertices are the cell's own (circumcentres of the Delaunay
//! triangles around `j`, at their circumradius from `X_n`), the Voronoi vertices of the centres
//! without `j` inside the cell (circumcentres of triples of `j`'s neighbours whose circle holds
//! no other neighbour and holds `X_j`), and points on the cell's edges, bounded by the edges'
//! ends. So: every such circumradius at most `rho` certifies the burial. Circumradii are bounded
//! from above with the rounding of their inputs' differences; the in-circle and orientation
//! tests are exact (`robust`, and spade's Delaunay).

use crate::geometry::Disc;
use robust::{incircle, orient2d, Coord};
use spade::handles::FixedVertexHandle;
use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation};

#[derive(Clone, Copy)]
struct V {
    p: Point2<f64>,
    idx: u32,
}

impl HasPosition for V {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.p
    }
}

const EPS: f64 = f64::EPSILON;

fn vertices(discs: &[Disc]) -> Vec<V> {
    discs
        .iter()
        .enumerate()
        .map(|(k, d)| V {
            p: Point2::new(d.x, d.y),
            idx: k as u32,
        })
        .collect()
}

fn coord(p: Point2<f64>) -> Coord<f64> {
    Coord { x: p.x, y: p.y }
}

/// An upper bound on the circumradius of the triangle `a b c`, or `None` when the rounding
/// cannot rule out a degenerate triangle. `R = |ab| |bc| |ca| / (2 |cross|)`; each difference
/// of two floats carries a relative error of at most `eps`, so the cross product is off by at
/// most `4 eps |ab| |ac|` (with room to spare) and each length by `2 eps` relative.
pub fn circumradius_upper(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>) -> Option<f64> {
    let len = |p: Point2<f64>, q: Point2<f64>| (q.x - p.x).hypot(q.y - p.y);
    circumradius_from(a, b, c, [len(a, b), len(a, c), len(b, c)])
}

/// [`circumradius_upper`] with the computed lengths `|ab|, |ac|, |bc|` given (`hypot` of the
/// differences, which does not depend on their order).
fn circumradius_from(
    a: Point2<f64>,
    b: Point2<f64>,
    c: Point2<f64>,
    [lab, lac, lbc]: [f64; 3],
) -> Option<f64> {
    let (ab, ac) = ([b.x - a.x, b.y - a.y], [c.x - a.x, c.y - a.y]);
    let cross = (ab[0] * ac[1] - ab[1] * ac[0]).abs();
    let den = cross - 8.0 * EPS * lab * lac;
    if den <= 0.0 {
        return None;
    }
    Some(lab * lac * lbc * (1.0 + 16.0 * EPS) / (2.0 * den))
}

/// Whether the vertex `h` is certainly buried (see the module doc) at radius `rho`.
fn buried(t: &DelaunayTriangulation<V>, h: FixedVertexHandle, rho: f64) -> bool {
    let v = t.vertex(h);
    let mut nb: Vec<Point2<f64>> = Vec::new();
    for e in v.out_edges() {
        if e.face().is_outer() {
            return false;
        }
        nb.push(e.to().position());
    }
    let x = v.position();
    let ok = |a, b, c| circumradius_upper(a, b, c).is_some_and(|r| r <= rho);
    let n = nb.len();
    // The cell's own vertices.
    for k in 0..n {
        if !ok(x, nb[k], nb[(k + 1) % n]) {
            return false;
        }
    }
    // Voronoi vertices of the centres without j inside the cell. The neighbours' distances
    // once (the caller keeps the degree small).
    let mut len = vec![0.0; n * n];
    for a in 0..n {
        for b in a + 1..n {
            len[a * n + b] = (nb[b].x - nb[a].x).hypot(nb[b].y - nb[a].y);
        }
    }
    for a in 0..n {
        for b in a + 1..n {
            for c in b + 1..n {
                let (mut pa, pb, mut pc) = (nb[a], nb[b], nb[c]);
                // Only a triple whose circumradius may exceed `rho` can refuse the burial.
                let sides = [len[a * n + b], len[a * n + c], len[b * n + c]];
                if circumradius_from(pa, pb, pc, sides).is_some_and(|r| r <= rho) {
                    continue;
                }
                let o = orient2d(coord(pa), coord(pb), coord(pc));
                if o == 0.0 {
                    continue;
                }
                if o < 0.0 {
                    std::mem::swap(&mut pa, &mut pc);
                }
                let inside = |q: Point2<f64>| incircle(coord(pa), coord(pb), coord(pc), coord(q));
                if inside(x) < 0.0 {
                    continue;
                }
                let empty = (0..n)
                    .filter(|&d| d != a && d != b && d != c)
                    .all(|d| inside(nb[d]) <= 0.0);
                if empty {
                    return false;
                }
            }
        }
    }
    true
}

/// The obstacle discs to keep when every collision disc is an obstacle disc grown by at least
/// `g0`: those not certainly buried at growth `g0` (module doc); all of them when the radii
/// differ or `g0` is negative or NaN. Deterministic: the order of `obstacles` decides which of two mutually
/// covering discs stays. Vertices of degree above `MAX_DEGREE` (24) are kept (the triple test is
/// cubic in the degree).
pub fn volume_obstacles(obstacles: &[Disc], g0: f64) -> Vec<Disc> {
    let equal = obstacles.windows(2).all(|w| w[0].r == w[1].r);
    if !equal || obstacles.len() < 4 || g0.is_nan() || g0 < 0.0 {
        return obstacles.to_vec();
    }
    let rho = (obstacles[0].r + g0) * (1.0 - 8.0 * EPS);
    let Ok(mut t) = DelaunayTriangulation::<V>::bulk_load_stable(vertices(obstacles)) else {
        return obstacles.to_vec();
    };
    const MAX_DEGREE: usize = 24;
    let mut h = 0;
    while h < t.num_vertices() {
        let fh = FixedVertexHandle::from_index(h);
        if t.vertex(fh).out_edges().count() <= MAX_DEGREE && buried(&t, fh, rho) {
            // The last vertex takes index h: test it next.
            t.remove(fh);
        } else {
            h += 1;
        }
    }
    let mut keep: Vec<u32> = t.vertices().map(|v| v.data().idx).collect();
    keep.sort_unstable();
    keep.into_iter().map(|k| obstacles[k as usize]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn covered(discs: &[Disc], p: [f64; 2], grow: f64) -> bool {
        discs
            .iter()
            .any(|d| (d.x - p[0]).hypot(d.y - p[1]) < d.r + grow)
    }

    /// Points where a wrongly dropped disc shows: its own centre, the circumcentres of the
    /// full set's triangles, and random points.
    fn probes(discs: &[Disc], rng: &mut ChaCha8Rng, extent: f64) -> Vec<[f64; 2]> {
        let mut out: Vec<[f64; 2]> = discs.iter().map(|d| [d.x, d.y]).collect();
        let t = DelaunayTriangulation::<V>::bulk_load_stable(vertices(discs)).unwrap();
        for f in t.inner_faces() {
            let [a, b, c] = f.positions();
            let d = 2.0 * (a.x * (b.y - c.y) + b.x * (c.y - a.y) + c.x * (a.y - b.y));
            if d.abs() > 1e-12 {
                let (a2, b2, c2) = (
                    a.x * a.x + a.y * a.y,
                    b.x * b.x + b.y * b.y,
                    c.x * c.x + c.y * c.y,
                );
                out.push([
                    (a2 * (b.y - c.y) + b2 * (c.y - a.y) + c2 * (a.y - b.y)) / d,
                    (a2 * (c.x - b.x) + b2 * (a.x - c.x) + c2 * (b.x - a.x)) / d,
                ]);
            }
        }
        for _ in 0..20000 {
            out.push([rng.random::<f64>() * extent, rng.random::<f64>() * extent]);
        }
        out
    }

    /// The union of the kept discs equals the union of all, at the certified growth and above,
    /// on random equal-radius fields of several densities.
    #[test]
    fn kept_discs_have_the_same_union() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut removed = 0;
        for (n, r, g0) in [
            (400, 0.3, 0.5),
            (900, 0.2, 0.3),
            (300, 1.0, 0.0),
            (600, 0.1, 1.0),
        ] {
            let discs: Vec<Disc> = (0..n)
                .map(|_| Disc::new(rng.random::<f64>() * 10.0, rng.random::<f64>() * 10.0, r))
                .collect();
            let kept = volume_obstacles(&discs, g0);
            removed += discs.len() - kept.len();
            let pts = probes(&discs, &mut rng, 10.0);
            for grow in [g0, g0 + 0.01, g0 + 0.7] {
                for p in &pts {
                    if covered(&discs, *p, grow) {
                        assert!(
                            covered(&kept, *p, grow),
                            "{n} {r} {g0}: {p:?} lost at {grow}"
                        );
                    }
                }
            }
        }
        assert!(removed > 500, "{removed}");
    }

    /// A centre inside a regular hexagon of neighbours at distance s: its incident triangles
    /// have circumradius s / sqrt 3, but without it the centre itself is at s from every
    /// other. Between the two it must stay; above s it may go.
    #[test]
    fn the_hole_left_by_a_removal_is_checked() {
        let s = 1.0;
        let mut discs = vec![Disc::new(0.0, 0.0, 0.1)];
        for k in 0..6 {
            let a = k as f64 * std::f64::consts::FRAC_PI_3;
            discs.push(Disc::new(s * a.cos(), s * a.sin(), 0.1));
        }
        // Between s / sqrt 3 and s: the centre is not covered by the others.
        let kept = volume_obstacles(&discs, 0.8 - 0.1);
        assert!(kept.iter().any(|d| d.x == 0.0 && d.y == 0.0), "{kept:?}");
        // Above s: the others cover it.
        let kept = volume_obstacles(&discs, 1.05 - 0.1);
        assert!(!kept.iter().any(|d| d.x == 0.0 && d.y == 0.0), "{kept:?}");
    }

    #[test]
    fn unequal_radii_keep_everything_and_circumradius_bounds_from_above() {
        let discs = vec![
            Disc::new(0.0, 0.0, 1.0),
            Disc::new(0.1, 0.0, 1.0),
            Disc::new(0.0, 0.1, 1.0),
            Disc::new(0.05, 0.05, 0.9),
        ];
        assert_eq!(volume_obstacles(&discs, 1.0).len(), 4);
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for _ in 0..1000 {
            let mut p = || {
                Point2::new(
                    rng.random::<f64>() * 4.0 - 2.0,
                    rng.random::<f64>() * 4.0 - 2.0,
                )
            };
            let (a, b, c) = (p(), p(), p());
            let len = |u: Point2<f64>, v: Point2<f64>| (u.x - v.x).hypot(u.y - v.y);
            let area2 = ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)).abs();
            if let Some(r) = circumradius_upper(a, b, c) {
                let exact = len(a, b) * len(b, c) * len(c, a) / (2.0 * area2);
                assert!(r >= exact && r <= exact * (1.0 + 1e-9), "{r} {exact}");
            }
        }
        let flat = circumradius_upper(
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(2.0, 0.0),
        );
        assert!(flat.is_none());
    }
}
