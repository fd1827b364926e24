//! 3-D Delaunay triangulation by incremental insertion (Bowyer 1981; Watson 1981) on
//! Shewchuk's exact `orient3d` / `insphere` predicates (the `robust` crate).
//!
//! - **Outer boundary**: four far "super" vertices enclose the input; tetrahedra that use one
//!   are *infinite*. Every tetrahedron of the result has an empty circumsphere with respect to
//!   every vertex (input and super), so the finite ones are Delaunay tetrahedra of the input;
//!   near the convex hull a thin sliver of the hull may be covered by infinite tetrahedra
//!   instead of finite ones (callers that need the hull treat infinite tetrahedra as outside).
//! - **Degenerate input**: predicates are exact, a point is inserted only into tetrahedra whose
//!   circumsphere contains it strictly, so co-spherical and co-planar points give a valid (one
//!   of several) Delaunay triangulation; a point equal to an earlier one is merged into it
//!   ([`Delaunay3::representative`]). Non-finite coordinates are refused.
//! - **Speed**: biased randomized insertion order (BRIO, Amenta, Choi and Rote 2003) with each
//!   round sorted along a Morton curve, point location by a visibility walk from the last
//!   created tetrahedron, adjacency in flat arrays, a free list for deleted slots.
//!
//! Tetrahedron `t` has vertices `vertices(t) = [v0, v1, v2, v3]` with
//! `orient3d(v0, v1, v2, v3) > 0` (Shewchuk's sign convention) and `neighbors(t)[i]` is the
//! tetrahedron across the face opposite `v_i`.

use crate::error::{Error, Result};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use robust::{insphere, orient3d, Coord3D};

/// No neighbour (only the super tetrahedron's outer faces).
pub const NONE: u32 = u32::MAX;
const DEAD: u32 = u32::MAX;

fn c3(p: &[f64; 3]) -> Coord3D<f64> {
    Coord3D {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

/// Exact orientation, positive when `d` is on the positive side of `(a, b, c)` as defined by
/// Shewchuk (`a, b, c` counterclockwise seen from above, `d` below).
pub fn orient(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3]) -> f64 {
    orient3d(c3(a), c3(b), c3(c), c3(d))
}

/// Exact in-sphere test for a positively oriented `(a, b, c, d)`: positive when `e` is strictly
/// inside their circumsphere.
pub fn in_sphere(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3], e: &[f64; 3]) -> f64 {
    insphere(c3(a), c3(b), c3(c), c3(d), c3(e))
}

/// Signed volume of a tetrahedron (positive for Shewchuk-positive orientation), in floating
/// point.
pub fn signed_volume(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3]) -> f64 {
    let u = [a[0] - d[0], a[1] - d[1], a[2] - d[2]];
    let v = [b[0] - d[0], b[1] - d[1], b[2] - d[2]];
    let w = [c[0] - d[0], c[1] - d[1], c[2] - d[2]];
    (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
        + u[2] * (v[0] * w[1] - v[1] * w[0]))
        / 6.0
}

/// A boundary face of the insertion cavity: the new tetrahedron it gives and its outer
/// neighbour.
struct CavityFace {
    verts: [u32; 4],
    /// Index (in `verts`) of the new point; the face is opposite it.
    apex: usize,
    outside: u32,
    /// Index of the face in `outside`'s neighbour list.
    outside_slot: usize,
}

#[derive(Default)]
struct Scratch {
    cavity: Vec<u32>,
    faces: Vec<CavityFace>,
    created: Vec<u32>,
    edges: Vec<(u64, u32, u8)>,
}

/// A 3-D Delaunay triangulation (see the module documentation).
pub struct Delaunay3 {
    /// Input points, then the four super vertices.
    pts: Vec<[f64; 3]>,
    n: usize,
    rep: Vec<u32>,
    tv: Vec<[u32; 4]>,
    tn: Vec<[u32; 4]>,
    free: Vec<u32>,
    mark: Vec<u32>,
    epoch: u32,
    last: u32,
    walk_state: u64,
    fallback_scans: usize,
}

/// Morton code of a point quantised to 21 bits per axis.
fn morton(p: &[f64; 3], lo: &[f64; 3], inv: &[f64; 3]) -> u64 {
    fn spread(mut x: u64) -> u64 {
        x &= 0x1f_ffff;
        x = (x | (x << 32)) & 0x1f00000000ffff;
        x = (x | (x << 16)) & 0x1f0000ff0000ff;
        x = (x | (x << 8)) & 0x100f00f00f00f00f;
        x = (x | (x << 4)) & 0x10c30c30c30c30c3;
        x = (x | (x << 2)) & 0x1249249249249249;
        x
    }
    let q = |k: usize| (((p[k] - lo[k]) * inv[k]).clamp(0.0, 1.0) * 2_097_151.0) as u64;
    spread(q(0)) | (spread(q(1)) << 1) | (spread(q(2)) << 2)
}

/// Biased randomized insertion order: rounds of doubling size, each sorted along a Morton
/// curve.
fn brio_order(pts: &[[f64; 3]], seed: u64) -> Vec<u32> {
    let n = pts.len();
    let mut idx: Vec<u32> = (0..n as u32).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    idx.shuffle(&mut rng);
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in pts {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let inv: [f64; 3] = std::array::from_fn(|k| {
        let e = hi[k] - lo[k];
        if e > 0.0 {
            1.0 / e
        } else {
            0.0
        }
    });
    let mut cuts = vec![n];
    let mut m = n;
    while m > 64 {
        m /= 2;
        cuts.push(m);
    }
    cuts.push(0);
    cuts.reverse();
    for w in cuts.windows(2) {
        idx[w[0]..w[1]].sort_by_cached_key(|&i| morton(&pts[i as usize], &lo, &inv));
    }
    idx
}

impl Delaunay3 {
    /// Triangulates `points`; `seed` fixes the insertion order (the triangulation is unique
    /// up to co-spherical ties).
    pub fn new(points: &[[f64; 3]], seed: u64) -> Result<Delaunay3> {
        if let Some((i, p)) = points
            .iter()
            .enumerate()
            .find(|(_, p)| !p.iter().all(|x| x.is_finite()))
        {
            return Err(Error::Other(format!(
                "delaunay: point {i} = {p:?} has a non-finite coordinate"
            )));
        }
        if points.len() >= (u32::MAX / 8) as usize {
            return Err(Error::Other(format!(
                "delaunay: {} points are too many",
                points.len()
            )));
        }
        let n = points.len();
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in points {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if n == 0 {
            lo = [0.0; 3];
            hi = [0.0; 3];
        }
        let centre: [f64; 3] = std::array::from_fn(|k| 0.5 * (lo[k] + hi[k]));
        let extent = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
        let mag = centre.iter().map(|x| x.abs()).fold(0.0, f64::max);
        let s = if extent > 0.0 { extent } else { mag.max(1.0) };
        let k = 1e3 * s;
        let mut pts = points.to_vec();
        let dirs = [
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        ];
        for d in dirs {
            pts.push([
                centre[0] + k * d[0],
                centre[1] + k * d[1],
                centre[2] + k * d[2],
            ]);
        }
        let mut sv = [n as u32, n as u32 + 1, n as u32 + 2, n as u32 + 3];
        if orient(&pts[n], &pts[n + 1], &pts[n + 2], &pts[n + 3]) < 0.0 {
            sv.swap(0, 1);
        }
        let mut dt = Delaunay3 {
            pts,
            n,
            rep: (0..n as u32).collect(),
            tv: vec![sv],
            tn: vec![[NONE; 4]],
            free: Vec::new(),
            mark: vec![0],
            epoch: 0,
            last: 0,
            walk_state: seed ^ 0x9e37_79b9_7f4a_7c15,
            fallback_scans: 0,
        };
        let order = brio_order(points, seed);
        let mut scratch = Scratch::default();
        for v in order {
            dt.insert(v, &mut scratch)?;
        }
        Ok(dt)
    }

    /// Number of input points.
    pub fn input_len(&self) -> usize {
        self.n
    }

    /// Coordinates of a vertex (input index, or `input_len() + 0..4` for the super vertices).
    pub fn point(&self, v: u32) -> &[f64; 3] {
        &self.pts[v as usize]
    }

    /// The vertex an input point became: itself, or the earlier equal point it was merged into.
    pub fn representative(&self, i: usize) -> u32 {
        self.rep[i]
    }

    /// Whether a vertex is one of the four super vertices.
    pub fn is_super(&self, v: u32) -> bool {
        v as usize >= self.n
    }

    /// Number of tetrahedron slots (live and deleted); ids are below this.
    pub fn slot_count(&self) -> usize {
        self.tv.len()
    }

    /// Whether slot `t` holds a live tetrahedron.
    pub fn is_alive(&self, t: u32) -> bool {
        self.tv[t as usize][0] != DEAD
    }

    /// Whether a live tetrahedron has only input vertices.
    pub fn is_finite(&self, t: u32) -> bool {
        self.tv[t as usize].iter().all(|&v| (v as usize) < self.n)
    }

    pub fn vertices(&self, t: u32) -> [u32; 4] {
        self.tv[t as usize]
    }

    pub fn neighbors(&self, t: u32) -> [u32; 4] {
        self.tn[t as usize]
    }

    /// The four vertex coordinates of a tetrahedron.
    pub fn corners(&self, t: u32) -> [[f64; 3]; 4] {
        let v = self.tv[t as usize];
        std::array::from_fn(|i| self.pts[v[i] as usize])
    }

    /// Live tetrahedra.
    pub fn tets(&self) -> impl Iterator<Item = u32> + '_ {
        (0..self.tv.len() as u32).filter(move |&t| self.is_alive(t))
    }

    /// Live tetrahedra with only input vertices.
    pub fn finite_tets(&self) -> impl Iterator<Item = u32> + '_ {
        self.tets().filter(move |&t| self.is_finite(t))
    }

    /// How often point location gave up walking and scanned (0 in every test so far).
    pub fn fallback_scans(&self) -> usize {
        self.fallback_scans
    }

    fn next_rand(state: &mut u64) -> u64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        *state
    }

    /// A live tetrahedron containing `p` (closed), by a visibility walk from `start` (any live
    /// tetrahedron); `None` when `p` lies outside the super tetrahedron.
    pub fn locate(&self, p: &[f64; 3], start: u32) -> Option<u32> {
        let mut state = self.walk_state | 1;
        let (t, _) = self.walk(p, start, &mut state);
        t
    }

    /// A live tetrahedron to start walks from.
    pub fn any_tet(&self) -> u32 {
        if self.is_alive(self.last) {
            self.last
        } else {
            self.tets().next().unwrap_or(0)
        }
    }

    fn walk(&self, p: &[f64; 3], start: u32, state: &mut u64) -> (Option<u32>, bool) {
        let mut t = if (start as usize) < self.tv.len() && self.is_alive(start) {
            start
        } else {
            self.any_tet()
        };
        let limit = 4 * self.tv.len() + 64;
        let mut steps = 0;
        'walk: loop {
            let v = self.tv[t as usize];
            let r = (Self::next_rand(state) & 3) as usize;
            for j in 0..4 {
                let i = (r + j) & 3;
                let mut q = [
                    &self.pts[v[0] as usize],
                    &self.pts[v[1] as usize],
                    &self.pts[v[2] as usize],
                    &self.pts[v[3] as usize],
                ];
                q[i] = p;
                if orient(q[0], q[1], q[2], q[3]) < 0.0 {
                    let nb = self.tn[t as usize][i];
                    if nb == NONE {
                        return (None, false);
                    }
                    t = nb;
                    steps += 1;
                    if steps > limit {
                        break 'walk;
                    }
                    continue 'walk;
                }
            }
            return (Some(t), false);
        }
        (self.scan(p), true)
    }

    /// Brute-force location (fallback only).
    fn scan(&self, p: &[f64; 3]) -> Option<u32> {
        self.tets().find(|&t| {
            let c = self.corners(t);
            (0..4).all(|i| {
                let mut q = [&c[0], &c[1], &c[2], &c[3]];
                q[i] = p;
                orient(q[0], q[1], q[2], q[3]) >= 0.0
            })
        })
    }

    fn tet_in_sphere(&self, t: u32, p: &[f64; 3]) -> f64 {
        let c = self.corners(t);
        in_sphere(&c[0], &c[1], &c[2], &c[3], p)
    }

    fn alloc(&mut self) -> u32 {
        if let Some(t) = self.free.pop() {
            t
        } else {
            self.tv.push([DEAD; 4]);
            self.tn.push([NONE; 4]);
            self.mark.push(0);
            (self.tv.len() - 1) as u32
        }
    }

    fn insert(&mut self, v: u32, s: &mut Scratch) -> Result<()> {
        let p = self.pts[v as usize];
        let mut state = self.walk_state;
        let (found, scanned) = self.walk(&p, self.last, &mut state);
        self.walk_state = state;
        if scanned {
            self.fallback_scans += 1;
        }
        let t0 = found.ok_or_else(|| {
            Error::Other(format!(
                "delaunay: point {v} = {p:?} lies outside the super tetrahedron"
            ))
        })?;
        for &u in &self.tv[t0 as usize] {
            if self.pts[u as usize] == p {
                self.rep[v as usize] = self.rep[u as usize];
                return Ok(());
            }
        }
        self.epoch += 1;
        let in_cavity = 2 * self.epoch;
        let outside = in_cavity + 1;
        s.cavity.clear();
        s.faces.clear();
        self.mark[t0 as usize] = in_cavity;
        s.cavity.push(t0);
        let mut k = 0;
        while k < s.cavity.len() {
            let t = s.cavity[k];
            k += 1;
            for i in 0..4 {
                let nb = self.tn[t as usize][i];
                if nb != NONE {
                    let m = self.mark[nb as usize];
                    if m == in_cavity {
                        continue;
                    }
                    if m != outside {
                        if self.tet_in_sphere(nb, &p) > 0.0 {
                            self.mark[nb as usize] = in_cavity;
                            s.cavity.push(nb);
                            continue;
                        }
                        self.mark[nb as usize] = outside;
                    }
                }
                let mut verts = self.tv[t as usize];
                verts[i] = v;
                let outside_slot = if nb == NONE {
                    0
                } else {
                    self.tn[nb as usize]
                        .iter()
                        .position(|&x| x == t)
                        .ok_or_else(|| Error::Other("delaunay: broken adjacency".into()))?
                };
                s.faces.push(CavityFace {
                    verts,
                    apex: i,
                    outside: nb,
                    outside_slot,
                });
            }
        }
        for &t in &s.cavity {
            self.tv[t as usize] = [DEAD; 4];
            self.free.push(t);
        }
        s.created.clear();
        s.edges.clear();
        for fi in 0..s.faces.len() {
            let f = &s.faces[fi];
            let (verts, apex, nb, slot) = (f.verts, f.apex, f.outside, f.outside_slot);
            let c: [&[f64; 3]; 4] = std::array::from_fn(|i| &self.pts[verts[i] as usize]);
            if orient(c[0], c[1], c[2], c[3]) <= 0.0 {
                return Err(Error::Other(format!(
                    "delaunay: inserting point {v} = {p:?} made a flat tetrahedron (cavity not star-shaped)"
                )));
            }
            let t = self.alloc();
            self.tv[t as usize] = verts;
            self.tn[t as usize] = [NONE; 4];
            self.tn[t as usize][apex] = nb;
            if nb != NONE {
                self.tn[nb as usize][slot] = t;
            }
            s.created.push(t);
            for face in 0..4 {
                if face == apex {
                    continue;
                }
                let mut e = [0u32; 2];
                let mut m = 0;
                for (i, &x) in verts.iter().enumerate() {
                    if i != apex && i != face {
                        e[m] = x;
                        m += 1;
                    }
                }
                let key = ((e[0].min(e[1]) as u64) << 32) | e[0].max(e[1]) as u64;
                s.edges.push((key, t, face as u8));
            }
        }
        s.edges.sort_unstable_by_key(|e| e.0);
        if !s.edges.len().is_multiple_of(2) {
            return Err(Error::Other(
                "delaunay: cavity boundary is not closed".into(),
            ));
        }
        for pair in s.edges.chunks(2) {
            let (a, b) = (pair[0], pair[1]);
            if a.0 != b.0 {
                return Err(Error::Other(
                    "delaunay: cavity boundary is not a closed surface".into(),
                ));
            }
            self.tn[a.1 as usize][a.2 as usize] = b.1;
            self.tn[b.1 as usize][b.2 as usize] = a.1;
        }
        self.last = s.created[0];
        Ok(())
    }

    /// Checks every invariant: positive orientation, symmetric adjacency through equal faces,
    /// local Delaunay property of every face (the opposite vertex of a neighbour is not strictly
    /// inside), and that every non-merged input point is a vertex. Local Delaunay everywhere
    /// implies the global empty-circumsphere property (Delaunay's lemma).
    pub fn sanity_check(&self) -> std::result::Result<(), String> {
        let mut used = vec![false; self.pts.len()];
        for t in self.tets() {
            let v = self.tv[t as usize];
            let c = self.corners(t);
            if orient(&c[0], &c[1], &c[2], &c[3]) <= 0.0 {
                return Err(format!("tet {t} {v:?} is not positively oriented"));
            }
            for &x in &v {
                used[x as usize] = true;
            }
            for i in 0..4 {
                let nb = self.tn[t as usize][i];
                if nb == NONE {
                    if !v
                        .iter()
                        .enumerate()
                        .all(|(k, &x)| k == i || self.is_super(x))
                    {
                        return Err(format!(
                            "tet {t}: face {i} has no neighbour but is not a super face"
                        ));
                    }
                    continue;
                }
                if !self.is_alive(nb) {
                    return Err(format!("tet {t}: neighbour {nb} is dead"));
                }
                let w = self.tv[nb as usize];
                let Some(j) = self.tn[nb as usize].iter().position(|&x| x == t) else {
                    return Err(format!("tet {t}: neighbour {nb} does not point back"));
                };
                let mut fa: Vec<u32> = (0..4).filter(|&k| k != i).map(|k| v[k]).collect();
                let mut fb: Vec<u32> = (0..4).filter(|&k| k != j).map(|k| w[k]).collect();
                fa.sort_unstable();
                fb.sort_unstable();
                if fa != fb {
                    return Err(format!("tet {t} and {nb} do not share face {fa:?}"));
                }
                let opp = &self.pts[w[j] as usize];
                if in_sphere(&c[0], &c[1], &c[2], &c[3], opp) > 0.0 {
                    return Err(format!(
                        "tet {t}: vertex {} of neighbour {nb} is inside its circumsphere",
                        w[j]
                    ));
                }
            }
        }
        for (i, &is_used) in used.iter().enumerate().take(self.n) {
            if self.rep[i] as usize == i && !is_used {
                return Err(format!("input point {i} is not a vertex"));
            }
            if self.rep[i] as usize != i && self.pts[self.rep[i] as usize] != self.pts[i] {
                return Err(format!("input point {i} merged into a different point"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    fn random_points(n: usize, seed: u64) -> Vec<[f64; 3]> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                [
                    rng.random::<f64>(),
                    rng.random::<f64>(),
                    rng.random::<f64>(),
                ]
            })
            .collect()
    }

    #[test]
    fn empty_and_tiny_inputs() {
        for n in 0..4 {
            let dt = Delaunay3::new(&random_points(n, 1), 0).unwrap();
            dt.sanity_check().unwrap();
            assert_eq!(dt.finite_tets().count(), 0);
        }
        let dt = Delaunay3::new(&random_points(4, 1), 0).unwrap();
        dt.sanity_check().unwrap();
        assert_eq!(dt.finite_tets().count(), 1);
    }

    #[test]
    fn refuses_non_finite() {
        let e = Delaunay3::new(&[[0.0, f64::NAN, 0.0]], 0)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("point 0"), "{e}");
    }

    #[test]
    fn morton_orders_neighbours_together() {
        let lo = [0.0; 3];
        let inv = [1.0; 3];
        assert!(morton(&[0.0, 0.0, 0.0], &lo, &inv) < morton(&[1.0, 1.0, 1.0], &lo, &inv));
        assert_eq!(morton(&[1.0, 1.0, 1.0], &lo, &inv), (1u64 << 63) - 1);
    }

    #[test]
    fn random_points_are_delaunay() {
        let pts = random_points(2000, 7);
        let dt = Delaunay3::new(&pts, 3).unwrap();
        dt.sanity_check().unwrap();
        assert_eq!(dt.fallback_scans(), 0);
    }
}
