//! A uniform grid of points, stored as one list per cell (compressed rows), for the many small
//! box queries of the volume bounds. An R-tree (rstar, used elsewhere) answers the same
//! queries, but here the points are dense and of one scale, the queries number in the tens of
//! thousands per slice, and a grid with cells about the query's size visits a few cells each.

/// Points binned by a uniform grid: `cells` lists, per cell, indices into the caller's points.
#[derive(Clone, Debug, Default)]
pub struct PointBins {
    x0: f64,
    y0: f64,
    /// The largest coordinates of the points.
    x1: f64,
    y1: f64,
    cell: f64,
    nx: usize,
    ny: usize,
    /// Per cell, its entries are `items[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    items: Vec<u32>,
}

impl PointBins {
    /// Bins `points` with cells at least `cell` wide, coarsened until there are at most about
    /// `4 n + 1024` cells. Points that are not finite go nowhere.
    pub fn new(points: &[[f64; 2]], cell: f64) -> Self {
        let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for p in points
            .iter()
            .filter(|p| p[0].is_finite() && p[1].is_finite())
        {
            x0 = x0.min(p[0]);
            y0 = y0.min(p[1]);
            x1 = x1.max(p[0]);
            y1 = y1.max(p[1]);
        }
        if x0 > x1 || cell.is_nan() || cell <= 0.0 {
            return Self::default();
        }
        let mut cell = cell.min(f64::MAX / 4.0);
        let cap = 4.0 * points.len() as f64 + 1024.0;
        while ((x1 - x0) / cell + 1.0) * ((y1 - y0) / cell + 1.0) > cap {
            cell *= 2.0;
        }
        let nx = ((x1 - x0) / cell) as usize + 1;
        let ny = ((y1 - y0) / cell) as usize + 1;
        let mut bins = PointBins {
            x0,
            y0,
            x1,
            y1,
            cell,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            items: Vec::new(),
        };
        let keys: Vec<Option<usize>> = points.iter().map(|&p| bins.key(p)).collect();
        for k in keys.iter().flatten() {
            bins.start[k + 1] += 1;
        }
        for k in 0..nx * ny {
            bins.start[k + 1] += bins.start[k];
        }
        let mut fill: Vec<u32> = bins.start[..nx * ny].to_vec();
        bins.items = vec![0; bins.start[nx * ny] as usize];
        for (i, k) in keys.iter().enumerate() {
            if let Some(k) = *k {
                bins.items[fill[k] as usize] = i as u32;
                fill[k] += 1;
            }
        }
        bins
    }

    /// The cell column (or row) of coordinate `v` on an axis starting at `v0`, clamped to the
    /// grid. `(v - v0) / cell` is rounded monotonically in `v` and `as` saturates, so a point
    /// inside a box lands in a cell of the box's range.
    fn index(&self, v: f64, v0: f64, n: usize) -> usize {
        (((v - v0) / self.cell) as usize).min(n - 1)
    }

    fn key(&self, p: [f64; 2]) -> Option<usize> {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return None;
        }
        Some(self.index(p[0], self.x0, self.nx) + self.nx * self.index(p[1], self.y0, self.ny))
    }

    /// Every point inside the closed box `[lo, hi]`, and others of the cells it meets (the
    /// caller applies its exact test).
    pub fn in_box(&self, lo: [f64; 2], hi: [f64; 2]) -> impl Iterator<Item = u32> + '_ {
        self.rows_in_box(lo, hi).flatten().copied()
    }

    /// The points of [`PointBins::in_box`], one slice per row of cells (for callers that loop
    /// over them directly).
    pub fn rows_in_box(&self, lo: [f64; 2], hi: [f64; 2]) -> impl Iterator<Item = &[u32]> + '_ {
        let empty = self.nx == 0
            || !(lo[0] <= hi[0] && lo[1] <= hi[1])
            || hi[0] < self.x0
            || hi[1] < self.y0
            || lo[0] > self.x1
            || lo[1] > self.y1;
        let (ix0, ix1, iy0, iy1) = if empty {
            (1, 0, 1, 0)
        } else {
            (
                self.index(lo[0], self.x0, self.nx),
                self.index(hi[0], self.x0, self.nx),
                self.index(lo[1], self.y0, self.ny),
                self.index(hi[1], self.y0, self.ny),
            )
        };
        (iy0..=iy1).map(move |iy| {
            let row = self.nx * iy;
            let (a, b) = (self.start[row + ix0], self.start[row + ix1 + 1]);
            &self.items[a as usize..b as usize]
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn box_queries_return_every_point_inside() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        for (offset, scale) in [(0.0, 1.0), (1e6, 1.0), (-3e8, 50.0)] {
            let pts: Vec<[f64; 2]> = (0..500)
                .map(|_| {
                    [
                        offset + scale * rng.random_range(-10.0..10.0),
                        offset + scale * rng.random_range(-4.0..4.0),
                    ]
                })
                .collect();
            for cell in [0.01 * scale, 0.7 * scale, 30.0 * scale] {
                let bins = PointBins::new(&pts, cell);
                for _ in 0..200 {
                    let c = pts[rng.random_range(0..pts.len())];
                    let r = scale * rng.random_range(0.0..3.0);
                    let (lo, hi) = ([c[0] - r, c[1] - r], [c[0] + r, c[1] + r]);
                    let mut got: Vec<u32> = bins.in_box(lo, hi).collect();
                    got.sort_unstable();
                    assert!(got.windows(2).all(|w| w[0] < w[1]), "an index twice");
                    for (i, p) in pts.iter().enumerate() {
                        let inside = (0..2).all(|k| lo[k] <= p[k] && p[k] <= hi[k]);
                        if inside {
                            assert!(got.binary_search(&(i as u32)).is_ok(), "missed {p:?}");
                        }
                    }
                }
                // A box beyond the points on every side meets nothing.
                let far = offset + scale * 100.0;
                assert_eq!(bins.in_box([far, far], [far + 1.0, far + 1.0]).count(), 0);
                assert_eq!(bins.in_box([-far, -far], [-far, -far]).count(), 0);
            }
        }
    }

    #[test]
    fn empty_and_degenerate_inputs() {
        assert_eq!(
            PointBins::new(&[], 1.0).in_box([0.0; 2], [1.0; 2]).count(),
            0
        );
        let one = PointBins::new(&[[2.0, 3.0]], 1.0);
        assert_eq!(
            one.in_box([2.0, 3.0], [2.0, 3.0]).collect::<Vec<_>>(),
            vec![0]
        );
        assert_eq!(one.in_box([3.0, 3.0], [2.0, 3.0]).count(), 0, "lo above hi");
        let nan = PointBins::new(&[[f64::NAN, 0.0], [1.0, 1.0]], 0.5);
        assert_eq!(nan.in_box([0.0; 2], [2.0; 2]).collect::<Vec<_>>(), vec![1]);
        assert_eq!(
            PointBins::new(&[[0.0, 0.0]], 0.0)
                .in_box([0.0; 2], [0.0; 2])
                .count(),
            0
        );
    }
}
