//! Smallest enclosing circle of a point set (Welzl's algorithm, iterative form), used to
//! choose the reference point G so that `rho = max |Y_i|` is small.

use super::P2;

fn circle_two(a: &P2, b: &P2) -> (P2, f64) {
    let c = P2::new(0.5 * (a.x + b.x), 0.5 * (a.y + b.y));
    (c, (a - c).norm())
}

fn circle_three(a: &P2, b: &P2, c: &P2) -> Option<(P2, f64)> {
    let bx = b.x - a.x;
    let by = b.y - a.y;
    let cx = c.x - a.x;
    let cy = c.y - a.y;
    let d = 2.0 * (bx * cy - by * cx);
    if d.abs() < 1e-300 {
        return None;
    }
    let b2 = bx * bx + by * by;
    let c2 = cx * cx + cy * cy;
    let ux = (cy * b2 - by * c2) / d;
    let uy = (bx * c2 - cx * b2) / d;
    let centre = P2::new(a.x + ux, a.y + uy);
    Some((centre, (ux * ux + uy * uy).sqrt()))
}

fn inside(c: &(P2, f64), p: &P2) -> bool {
    (p - c.0).norm() <= c.1 * (1.0 + 1e-12) + 1e-300
}

/// Centre and radius of the smallest circle containing every point. The result is
/// deterministic for a given input order (no shuffling). Empty input gives the origin.
pub fn smallest_enclosing_circle(points: &[P2]) -> (P2, f64) {
    if points.is_empty() {
        return (P2::origin(), 0.0);
    }
    let mut c = (points[0], 0.0);
    for i in 1..points.len() {
        if inside(&c, &points[i]) {
            continue;
        }
        c = (points[i], 0.0);
        for j in 0..i {
            if inside(&c, &points[j]) {
                continue;
            }
            c = circle_two(&points[i], &points[j]);
            for k in 0..j {
                if inside(&c, &points[k]) {
                    continue;
                }
                c = circle_three(&points[i], &points[j], &points[k])
                    .unwrap_or_else(|| farthest_pair(&points[i], &points[j], &points[k]));
            }
        }
    }
    // Radius so that every point is inside without relying on the tolerance above.
    let r = points.iter().map(|p| (p - c.0).norm()).fold(0.0, f64::max);
    (c.0, r)
}

fn farthest_pair(a: &P2, b: &P2, c: &P2) -> (P2, f64) {
    let candidates = [circle_two(a, b), circle_two(a, c), circle_two(b, c)];
    candidates
        .into_iter()
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .expect("three candidates")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degenerate_inputs() {
        assert_eq!(smallest_enclosing_circle(&[]).1, 0.0);
        let (c, r) = smallest_enclosing_circle(&[P2::new(2.0, 3.0)]);
        assert_eq!((c.x, c.y, r), (2.0, 3.0, 0.0));
        // Collinear points: the circle spans the extreme pair.
        let pts: Vec<P2> = (0..5).map(|i| P2::new(i as f64, 0.0)).collect();
        let (c, r) = smallest_enclosing_circle(&pts);
        assert!((c.x - 2.0).abs() < 1e-12 && c.y.abs() < 1e-12 && (r - 2.0).abs() < 1e-12);
        // Duplicates.
        let pts = vec![P2::new(1.0, 1.0); 4];
        assert_eq!(smallest_enclosing_circle(&pts).1, 0.0);
    }

    #[test]
    fn encloses_random_points_and_is_small() {
        let mut s = 12345u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64) / ((1u64 << 53) as f64)
        };
        for _ in 0..50 {
            let pts: Vec<P2> = (0..30)
                .map(|_| P2::new(rnd() * 10.0, rnd() * 4.0))
                .collect();
            let (c, r) = smallest_enclosing_circle(&pts);
            for p in &pts {
                assert!((p - c).norm() <= r + 1e-12);
            }
            // No smaller than half the diameter of the set.
            let mut diam: f64 = 0.0;
            for p in &pts {
                for q in &pts {
                    diam = diam.max((p - q).norm());
                }
            }
            assert!(r >= diam / 2.0 - 1e-12);
            assert!(r <= diam / 3f64.sqrt() + 1e-9);
        }
    }
}
