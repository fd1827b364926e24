//! Pruning collision discs buried deep inside the collision set of a slice.
//!
//! Dropping any collision disc only shrinks the approximated collision set, so it is always
//! sound (the free cells can only grow; `collision` answers still come from kept discs). The
//! aim is speed without losing tightness: a disc `(c, rad)` is dropped only when the ball
//! `B(c, (1 + margin) rad)` is certainly inside the slice's collision set, so the kept discs
//! still form a band of width `margin * rad` along its boundary.
//!
//! Depth into the collision set is estimated through the obstacles: if the obstacle union
//! contains `B(c + Rot(phi) Y_i, t)`, the collision set contains `B(c, t + r_i - shrink)`. The
//! obstacle depth comes from a grid built once per build: a cell is solid when its centre lies
//! in an obstacle disc; an exact Euclidean distance transform (Felzenszwalb and Huttenlocher,
//! "Distance transforms of sampled functions", 2012) gives the distance to the nearest
//! non-solid cell centre, minus the cell diagonal. The estimate is good to about a cell
//! diagonal (a quarter of the smallest obstacle radius); it need not be certified, because
//! dropping a disc never costs soundness, only (in theory) tightness, which the tests compare
//! with pruning switched off.

use crate::geometry::Disc;

/// Estimates (from below, up to the grid resolution) of the depth of points inside the
/// obstacle union.
#[derive(Clone, Debug)]
pub struct DepthGrid {
    x0: f64,
    y0: f64,
    cell: f64,
    nx: usize,
    ny: usize,
    depth: Vec<f32>,
}

/// Stands for "no site" in the distance transform (finite, so that no `inf - inf` occurs).
const FAR: f64 = 1e12;

/// 1-D squared distance transform of `f` (Felzenszwalb and Huttenlocher): `out[q] = min_p
/// (q - p)^2 + f[p]`.
fn dt1(f: &[f64], out: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    if n == 0 {
        return;
    }
    let mut k = 0usize;
    v[0] = 0;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    let inter = |q: usize, p: usize| {
        ((f[q] + (q * q) as f64) - (f[p] + (p * p) as f64)) / (2.0 * (q as f64 - p as f64))
    };
    for q in 1..n {
        let mut s = inter(q, v[k]);
        while s <= z[k] {
            k -= 1;
            s = inter(q, v[k]);
        }
        k += 1;
        v[k] = q;
        z[k] = s;
        z[k + 1] = f64::INFINITY;
    }
    k = 0;
    for (q, o) in out.iter_mut().enumerate() {
        while z[k + 1] < q as f64 {
            k += 1;
        }
        let p = v[k];
        *o = (q as f64 - p as f64).powi(2) + f[p];
    }
}

impl DepthGrid {
    /// The grid over the obstacles, with about `max_cells` cells at most and cells no larger
    /// than a quarter of the smallest obstacle radius.
    pub fn new(obstacles: &[Disc], max_cells: usize) -> Option<DepthGrid> {
        if obstacles.is_empty() {
            return None;
        }
        let (mut x0, mut y0, mut x1, mut y1) = (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        );
        let mut rmin = f64::INFINITY;
        for d in obstacles {
            x0 = x0.min(d.x - d.r);
            y0 = y0.min(d.y - d.r);
            x1 = x1.max(d.x + d.r);
            y1 = y1.max(d.y + d.r);
            rmin = rmin.min(d.r);
        }
        let area = (x1 - x0) * (y1 - y0);
        let cell = (0.25 * rmin).max((area / max_cells as f64).sqrt());
        if !(cell > 0.0 && cell.is_finite()) {
            return None;
        }
        // One non-solid cell of padding on each side.
        let x0 = x0 - cell;
        let y0 = y0 - cell;
        let nx = ((x1 - x0) / cell).ceil() as usize + 2;
        let ny = ((y1 - y0) / cell).ceil() as usize + 2;
        let half_diag = cell * std::f64::consts::FRAC_1_SQRT_2;
        let mut solid = vec![false; nx * ny];
        for d in obstacles {
            let lim = d.r;
            if lim <= 0.0 {
                continue;
            }
            let i0 = (((d.x - lim - x0) / cell).floor().max(0.0)) as usize;
            let i1 = (((d.x + lim - x0) / cell).ceil() as usize).min(nx - 1);
            let j0 = (((d.y - lim - y0) / cell).floor().max(0.0)) as usize;
            let j1 = (((d.y + lim - y0) / cell).ceil() as usize).min(ny - 1);
            for j in j0..=j1 {
                let cy = y0 + (j as f64 + 0.5) * cell - d.y;
                for i in i0..=i1 {
                    let cx = x0 + (i as f64 + 0.5) * cell - d.x;
                    if cx * cx + cy * cy < lim * lim {
                        solid[j * nx + i] = true;
                    }
                }
            }
        }
        // Squared distance (in cells) to the nearest non-solid cell centre.
        let mut g: Vec<f64> = solid.iter().map(|&s| if s { FAR } else { 0.0 }).collect();
        let n = nx.max(ny);
        let (mut f, mut out, mut v, mut z) = (
            vec![0.0; n],
            vec![0.0; n],
            vec![0usize; n],
            vec![0.0; n + 1],
        );
        for j in 0..ny {
            f[..nx].copy_from_slice(&g[j * nx..(j + 1) * nx]);
            dt1(&f[..nx], &mut out[..nx], &mut v, &mut z);
            g[j * nx..(j + 1) * nx].copy_from_slice(&out[..nx]);
        }
        for i in 0..nx {
            for j in 0..ny {
                f[j] = g[j * nx + i];
            }
            dt1(&f[..ny], &mut out[..ny], &mut v, &mut z);
            for j in 0..ny {
                g[j * nx + i] = out[j];
            }
        }
        let depth = g
            .iter()
            .map(|&d2| ((d2.sqrt() * cell - 2.0 * half_diag).max(0.0) * (1.0 - 1e-6)) as f32)
            .collect();
        Some(DepthGrid {
            x0,
            y0,
            cell,
            nx,
            ny,
            depth,
        })
    }

    /// The depth estimate of `(x, y)` in the obstacle union (0 outside it).
    #[inline]
    pub fn depth(&self, x: f64, y: f64) -> f64 {
        let i = (x - self.x0) / self.cell;
        let j = (y - self.y0) / self.cell;
        if !(i >= 0.0 && j >= 0.0) {
            return 0.0;
        }
        let (i, j) = (i as usize, j as usize);
        if i >= self.nx || j >= self.ny {
            return 0.0;
        }
        self.depth[j * self.nx + i] as f64
    }
}

/// Collision discs of the core at `phi`, without those certainly buried deeper than
/// `(1 + margin) rad` (see the module doc).
pub fn pruned_collision_discs(
    obstacles: &[Disc],
    object: &[Disc],
    phi: f64,
    shrink: f64,
    grid: &DepthGrid,
    margin: f64,
) -> Vec<Disc> {
    let (s, c) = phi.sin_cos();
    let rot: Vec<(f64, f64)> = object
        .iter()
        .map(|d| (c * d.x - s * d.y, s * d.x + c * d.y))
        .collect();
    let m = object.len();
    let core: Vec<f64> = object.iter().map(|d| d.r - shrink).collect();
    let mut out = Vec::with_capacity(obstacles.len() * m);
    let mut probe = vec![0.0; m];
    for o in obstacles {
        // Depth bound of the collision set at X_j - Rot Y_l, through object disc i:
        // depth(X_j + Rot (Y_i - Y_l)) + r_i - shrink.
        for l in 0..m {
            let cx = o.x - rot[l].0;
            let cy = o.y - rot[l].1;
            let rad = o.r + core[l];
            let need = (1.0 + margin) * rad;
            let mut buried = false;
            for i in 0..m {
                probe[i] = grid.depth(cx + rot[i].0, cy + rot[i].1) + core[i];
                if probe[i] >= need {
                    buried = true;
                    break;
                }
            }
            if !buried {
                out.push(Disc::new(cx, cy, rad));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn depth_is_a_lower_bound() {
        // A row of overlapping discs forming a thick band around y = 0.
        let discs: Vec<Disc> = (0..40).map(|k| Disc::new(k as f64, 0.0, 5.0)).collect();
        let g = DepthGrid::new(&discs, 100_000).unwrap();
        for k in 0..400 {
            let x = -6.0 + k as f64 * 0.13;
            for yy in 0..20 {
                let y = -6.0 + yy as f64 * 0.6;
                // True depth: distance to the complement of the union of discs.
                let inside: f64 = discs
                    .iter()
                    .map(|d| d.r - ((x - d.x).hypot(y - d.y)))
                    .fold(f64::NEG_INFINITY, f64::max);
                let d = g.depth(x, y);
                if inside <= 0.0 {
                    assert_eq!(d, 0.0, "({x},{y}) outside has depth {d}");
                }
                // The depth of the union is at least the depth in the best single disc and at
                // most the distance to the band's edge |y| = 5.
                assert!(d <= (5.0 - y.abs()).max(0.0) + 1e-9, "({x},{y}): {d}");
            }
        }
        // Deep in the middle of the band the bound is useful.
        assert!(g.depth(20.0, 0.0) > 1.5, "{}", g.depth(20.0, 0.0));
    }
}
