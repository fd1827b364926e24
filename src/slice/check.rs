//! An independent checker of the slice method's certificates, written apart from the builder
//! and used by the tests (the spade-style `sanity_check`). It re-derives every claim by other
//! means: sampling points of blocked edges and covered triangles against the discs, walking
//! the unblocked adjacency, overlapping free triangles of adjacent slices by brute force with
//! segment-crossing tests, and checking `collision` answers against the ball-model distance.

use super::cells::SliceCells;
use super::solution::SliceSolution;
use crate::collision::BallModel;
use crate::geometry::{barycentric_grid, orient, segments_intersect, Disc, Pose, P2};
use crate::method::{Location, Solution};
use rand::{Rng, SeedableRng};

fn in_disc(p: &P2, d: &Disc) -> bool {
    (p.x - d.x).powi(2) + (p.y - d.y).powi(2) < d.r * d.r
}

/// Problems with one slice's cells: blocked edges and covered triangles not covered by their
/// discs (at `samples` points per edge, about `samples^2 / 2` per triangle), and components
/// not closed under adjacency through unblocked edges.
pub fn check_cells(cells: &SliceCells, samples: usize) -> Vec<String> {
    let mut problems = Vec::new();
    let n = samples.max(2);
    for (i, e) in cells.edges.iter().enumerate() {
        if !e.blocked {
            continue;
        }
        let (a, b) = (cells.discs[e.a], cells.discs[e.b]);
        for s in 0..=n {
            let t = s as f64 / n as f64;
            let p = P2::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
            if !in_disc(&p, &a) && !in_disc(&p, &b) {
                problems.push(format!(
                    "blocked edge {i} ({a:?}, {b:?}): point {p:?} is free"
                ));
                break;
            }
        }
    }
    for (i, tri) in cells.triangles.iter().enumerate() {
        let d = tri.map(|v| cells.discs[v]);
        if cells.covered[i] {
            if cells.triangle_comp[i].is_some() {
                problems.push(format!("covered triangle {i} has a component"));
            }
            let corners = d.map(|x| [x.x, x.y]);
            if let Some(p) = barycentric_grid(corners, n)
                .map(p2)
                .find(|p| !d.iter().any(|x| in_disc(p, x)))
            {
                problems.push(format!("covered triangle {i} {d:?}: point {p:?} is free"));
            }
        } else if cells.triangle_comp[i].is_none() && !cells.void[i] {
            problems.push(format!("free triangle {i} has no component"));
        }
    }
    let comp_of = |f: Option<usize>| -> Option<Option<u32>> {
        match f {
            None => Some(Some(0)),
            Some(t) if cells.covered[t] => None,
            // Void triangles (removed holes) must form whole components of their own: `None`
            // differs from every component.
            Some(t) => Some(cells.triangle_comp[t]),
        }
    };
    for (i, e) in cells.edges.iter().enumerate() {
        if e.blocked {
            continue;
        }
        if let (Some(a), Some(b)) = (comp_of(e.faces[0]), comp_of(e.faces[1])) {
            if a != b {
                problems.push(format!(
                    "unblocked edge {i} joins free cells of components {a:?} and {b:?}"
                ));
            }
        }
    }
    problems
}

/// Problems with the holes removed from slice `k` (boundary pruning): each witness must lie
/// outside every triangulated disc and inside the slice's full (unpruned) collision set, and
/// every sampled point of a removed triangle inside that collision set.
pub fn check_holes(sol: &SliceSolution, k: usize) -> Vec<String> {
    let mut problems = Vec::new();
    let Ok(cells) = sol.slice_cells(k) else {
        return vec![format!("slice {k} does not rebuild")];
    };
    if !cells.void.iter().any(|&v| v) {
        return problems;
    }
    let sl = sol.partition().slices[k];
    let full =
        super::cells::collision_discs(&sol.obstacles, &sol.object, sl.phi, sol.partition().shrink);
    // Every sampled point of a void triangle lies in the full collision set.
    for (i, tri) in cells.triangles.iter().enumerate() {
        if !cells.void[i] {
            continue;
        }
        let corners = tri.map(|v| [cells.discs[v].x, cells.discs[v].y]);
        if let Some(q) = barycentric_grid(corners, 8)
            .map(p2)
            .find(|q| !full.iter().any(|d| in_disc(q, d)))
        {
            problems.push(format!(
                "slice {k}: void triangle {i} {corners:?} has a free point {q:?}"
            ));
        }
    }
    for w in &cells.holes {
        let p = P2::new(w[0], w[1]);
        if let Some(d) = cells.discs.iter().find(|d| in_disc(&p, d)) {
            problems.push(format!(
                "slice {k}: hole witness {w:?} inside a triangulated disc {d:?}"
            ));
        }
        if !full.iter().any(|d| in_disc(&p, d)) {
            problems.push(format!(
                "slice {k}: hole witness {w:?} is not in the collision set: a free region was removed"
            ));
        }
    }
    problems
}

fn p2(p: [f64; 2]) -> P2 {
    P2::new(p[0], p[1])
}

fn point_in_closed_triangle(p: &P2, t: &[[f64; 2]; 3]) -> bool {
    let o: Vec<f64> = (0..3)
        .map(|i| orient(&p2(t[i]), &p2(t[(i + 1) % 3]), p))
        .collect();
    o.iter().all(|&x| x >= 0.0) || o.iter().all(|&x| x <= 0.0)
}

/// Closed triangles intersect: an edge crossing, or a vertex of one inside the other.
fn overlap_brute(a: &[[f64; 2]; 3], b: &[[f64; 2]; 3]) -> bool {
    for i in 0..3 {
        for j in 0..3 {
            if segments_intersect(
                &p2(a[i]),
                &p2(a[(i + 1) % 3]),
                &p2(b[j]),
                &p2(b[(j + 1) % 3]),
            ) {
                return true;
            }
        }
    }
    point_in_closed_triangle(&p2(a[0]), b) || point_in_closed_triangle(&p2(b[0]), a)
}

/// Whether the common part of the two triangles lies in one of their six discs (the builder
/// skips joining such pairs: that part is in collision at the shared orientation). Checked
/// apart from the builder's clipping: the common part is the convex hull of the vertices of
/// each triangle inside the other and the crossings of their edges, so one disc must hold all
/// of those points.
fn overlap_covered(t: &super::cells::FreeTriangle, u: &super::cells::FreeTriangle) -> bool {
    let discs: Vec<Disc> = (0..3)
        .map(|k| Disc::new(t.p[k][0], t.p[k][1], t.rad[k]))
        .chain((0..3).map(|k| Disc::new(u.p[k][0], u.p[k][1], u.rad[k])))
        .collect();
    let mut pts: Vec<P2> = Vec::new();
    for (a, b) in [(t, u), (u, t)] {
        for v in &a.p {
            if point_in_closed_triangle(&p2(*v), &b.p) {
                pts.push(p2(*v));
            }
        }
    }
    for i in 0..3 {
        let (a0, a1) = (t.p[i], t.p[(i + 1) % 3]);
        for j in 0..3 {
            let (b0, b1) = (u.p[j], u.p[(j + 1) % 3]);
            let d = [a1[0] - a0[0], a1[1] - a0[1]];
            let e = [b1[0] - b0[0], b1[1] - b0[1]];
            let den = d[0] * e[1] - d[1] * e[0];
            if den == 0.0 {
                continue;
            }
            let w = [b0[0] - a0[0], b0[1] - a0[1]];
            let s = (w[0] * e[1] - w[1] * e[0]) / den;
            let r = (w[0] * d[1] - w[1] * d[0]) / den;
            if (-1e-9..=1.0 + 1e-9).contains(&s) && (-1e-9..=1.0 + 1e-9).contains(&r) {
                pts.push(P2::new(a0[0] + s * d[0], a0[1] + s * d[1]));
            }
        }
    }
    !pts.is_empty() && discs.iter().any(|d| pts.iter().all(|p| in_disc(p, d)))
}

fn strictly_inside_hull(p: &P2, hull: &[[f64; 2]]) -> bool {
    hull.len() >= 3
        && (0..hull.len()).all(|i| orient(&p2(hull[i]), &p2(hull[(i + 1) % hull.len()]), p) > 0.0)
}

/// Problems with the connectivity graph: overlapping free triangles of adjacent slices in
/// different components, triangles meeting the other slice's outer face (outside its open
/// hull) not joined to infinity, and outer faces not at infinity. Brute force over all
/// triangle pairs: for test-sized scenes.
pub fn check_graph(sol: &SliceSolution) -> Vec<String> {
    let mut problems = Vec::new();
    let s = sol.slice_count();
    for k in 0..s {
        if sol.global_component(k, 0) != sol.infinity() {
            problems.push(format!("slice {k}: outer face not at infinity"));
        }
    }
    let mut pairs: Vec<(usize, usize)> = (0..s).map(|k| (k, (k + 1) % s)).collect();
    if s < 2 {
        pairs.clear();
    }
    for (k, l) in pairs {
        for (a, b) in [(k, l), (l, k)] {
            let (fa, fb) = (sol.slice_free(a), sol.slice_free(b));
            for t in &fa.triangles {
                let ga = sol.global_component(a, t.comp);
                let meets_outer = t.p.iter().any(|&v| !strictly_inside_hull(&p2(v), &fb.hull));
                if meets_outer && ga != sol.infinity() {
                    problems.push(format!(
                        "slice {a} triangle {:?} meets slice {b}'s outer face but component {ga} is not infinity",
                        t.p
                    ));
                }
                for u in &fb.triangles {
                    let gb = sol.global_component(b, u.comp);
                    if ga != gb && overlap_brute(&t.p, &u.p) && !overlap_covered(t, u) {
                        problems.push(format!(
                            "slices {a}/{b}: overlapping free triangles {:?} / {:?} in components {ga} / {gb}",
                            t.p, u.p
                        ));
                    }
                }
            }
        }
    }
    problems
}

/// Problems with `collision` answers: random poses in `bounds` (seeded) that the solution calls
/// collision but the ball model calls free.
pub fn check_collisions(
    sol: &SliceSolution,
    obstacles: &[Disc],
    object: &[Disc],
    bounds: [f64; 4],
    samples: usize,
    seed: u64,
) -> Vec<String> {
    let ball = BallModel::from_discs(obstacles.to_vec(), object.to_vec());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut problems = Vec::new();
    for _ in 0..samples {
        let pose = Pose::new(
            rng.random_range(bounds[0]..bounds[2]),
            rng.random_range(bounds[1]..bounds[3]),
            rng.random_range(0.0..std::f64::consts::TAU),
        );
        if sol.locate(&pose) == Location::Collision && ball.signed_distance(&pose) >= 0.0 {
            problems.push(format!("pose {pose:?} called collision but is free"));
        }
    }
    problems
}
