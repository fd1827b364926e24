//! The McCarthy baseline's 3-D Delaunay triangulation, tested like a library: the invariant
//! check on every input, an independent brute-force empty-circumsphere check, degenerate inputs
//! first (co-planar, co-spherical, grid, collinear, duplicate points), hull coverage and point
//! location.

use cagebench::baselines::mccarthy::delaunay::{in_sphere, orient, signed_volume, Delaunay3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_points(n: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| std::array::from_fn(|_| rng.random::<f64>()))
        .collect()
}

fn cube_corners() -> Vec<[f64; 3]> {
    (0..8)
        .map(|i| std::array::from_fn(|k| ((i >> k) & 1) as f64))
        .collect()
}

fn grid(m: usize) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for i in 0..m {
        for j in 0..m {
            for k in 0..m {
                out.push([i as f64, j as f64, k as f64]);
            }
        }
    }
    out
}

/// Circumcentre relative to `c[0]` and squared radius, in floating point (independent of the
/// exact predicates).
fn circumsphere(c: &[[f64; 3]; 4]) -> Option<([f64; 3], f64)> {
    let a = c[0];
    let rows: Vec<[f64; 3]> = (1..4)
        .map(|i| std::array::from_fn(|k| c[i][k] - a[k]))
        .collect();
    let rhs: Vec<f64> = rows
        .iter()
        .map(|r| 0.5 * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]))
        .collect();
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let m = [rows[0], rows[1], rows[2]];
    let d = det(m);
    if d.abs() < 1e-300 {
        return None;
    }
    let mut x = [0.0; 3];
    for (col, xc) in x.iter_mut().enumerate() {
        let mut mm = m;
        for r in 0..3 {
            mm[r][col] = rhs[r];
        }
        *xc = det(mm) / d;
    }
    Some((x, x[0] * x[0] + x[1] * x[1] + x[2] * x[2]))
}

/// Every finite tetrahedron: positive volume, no input point strictly inside its circumsphere
/// (exact predicate), and no input point inside by more than a relative 1e-9 in floating point.
fn brute_force_empty_spheres(points: &[[f64; 3]], dt: &Delaunay3) {
    for t in dt.finite_tets() {
        let c = dt.corners(t);
        assert!(
            signed_volume(&c[0], &c[1], &c[2], &c[3]) > 0.0,
            "tet {t} not positive"
        );
        let sphere = circumsphere(&c);
        for p in points {
            assert!(
                in_sphere(&c[0], &c[1], &c[2], &c[3], p) <= 0.0,
                "tet {t} {c:?}: {p:?} inside (exact)"
            );
            if let Some((o, r2)) = sphere {
                let d2: f64 = (0..3).map(|k| ((p[k] - c[0][k]) - o[k]).powi(2)).sum();
                assert!(
                    d2 >= r2 * (1.0 - 1e-9) - 1e-12,
                    "tet {t}: {p:?} inside (float)"
                );
            }
        }
    }
}

fn check(points: &[[f64; 3]], seed: u64) -> Delaunay3 {
    let dt = Delaunay3::new(points, seed).expect("triangulates");
    dt.sanity_check().expect("sane");
    assert_eq!(dt.fallback_scans(), 0);
    if points.len() <= 400 {
        brute_force_empty_spheres(points, &dt);
    }
    dt
}

fn finite_volume(dt: &Delaunay3) -> f64 {
    dt.finite_tets()
        .map(|t| {
            let c = dt.corners(t);
            signed_volume(&c[0], &c[1], &c[2], &c[3])
        })
        .sum()
}

#[test]
fn cube_corners_are_cospherical() {
    let dt = check(&cube_corners(), 0);
    assert!(dt.finite_tets().count() >= 5);
    assert!(
        (finite_volume(&dt) - 1.0).abs() < 1e-12,
        "{}",
        finite_volume(&dt)
    );
}

#[test]
fn integer_grid_is_fully_degenerate() {
    for seed in 0..3 {
        let pts = grid(5);
        let dt = check(&pts, seed);
        assert!(
            (finite_volume(&dt) - 64.0).abs() < 1e-9,
            "{}",
            finite_volume(&dt)
        );
    }
}

#[test]
fn coplanar_points_give_no_finite_tetrahedra() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let pts: Vec<[f64; 3]> = (0..200)
        .map(|_| [rng.random::<f64>(), rng.random::<f64>(), 0.5])
        .collect();
    let dt = check(&pts, 0);
    assert_eq!(dt.finite_tets().count(), 0);
    // Plus one point off the plane: a cone over the planar triangulation.
    let mut more = pts.clone();
    more.push([0.5, 0.5, 1.0]);
    let dt = check(&more, 0);
    assert!(dt.finite_tets().count() > 100);
}

#[test]
fn collinear_points() {
    let pts: Vec<[f64; 3]> = (0..50)
        .map(|i| [i as f64, 2.0 * i as f64, -(i as f64)])
        .collect();
    let dt = check(&pts, 0);
    assert_eq!(dt.finite_tets().count(), 0);
}

#[test]
fn cospherical_integer_points() {
    // Every integer point with x^2 + y^2 + z^2 = 25 (exactly co-spherical), and the centre.
    let mut pts = Vec::new();
    for x in -5i32..=5 {
        for y in -5i32..=5 {
            for z in -5i32..=5 {
                if x * x + y * y + z * z == 25 {
                    pts.push([x as f64, y as f64, z as f64]);
                }
            }
        }
    }
    assert!(pts.len() > 20);
    check(&pts, 0);
    pts.push([0.0, 0.0, 0.0]);
    check(&pts, 5);
}

#[test]
fn duplicates_are_merged() {
    let base = random_points(100, 3);
    let mut pts = base.clone();
    pts.extend(base.iter().rev());
    pts.extend(cube_corners());
    pts.extend(cube_corners());
    let dt = check(&pts, 1);
    for i in 0..pts.len() {
        let r = dt.representative(i) as usize;
        assert_eq!(pts[r], pts[i]);
        assert_eq!(dt.representative(r) as usize, r);
    }
    let distinct: std::collections::BTreeSet<usize> = (0..pts.len())
        .map(|i| dt.representative(i) as usize)
        .collect();
    assert_eq!(distinct.len(), 108);
    // All identical.
    let same = vec![[1.0, 2.0, 3.0]; 30];
    let dt = check(&same, 0);
    assert!((0..30).all(|i| dt.representative(i) == dt.representative(0)));
}

#[test]
fn random_inputs_with_many_seeds() {
    for seed in 0..10 {
        let n = 50 + 35 * seed as usize;
        check(&random_points(n, seed), seed);
    }
}

#[test]
fn clustered_and_anisotropic_inputs() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    // A tight cluster far from the origin and a long thin slab.
    let mut pts: Vec<[f64; 3]> = (0..150)
        .map(|_| std::array::from_fn(|_| 1e6 + rng.random::<f64>() * 1e-3))
        .collect();
    check(&pts, 0);
    pts = (0..300)
        .map(|_| {
            [
                rng.random::<f64>() * 1e3,
                rng.random::<f64>(),
                rng.random::<f64>() * 1e-3,
            ]
        })
        .collect();
    check(&pts, 0);
}

#[test]
fn large_random_input_is_sane_and_covers_the_hull() {
    let mut pts = random_points(20_000, 4);
    pts.extend(cube_corners());
    let dt = check(&pts, 2);
    let v = finite_volume(&dt);
    assert!(v <= 1.0 + 1e-9 && v > 0.999, "finite volume {v}");
}

#[test]
fn locate_finds_a_containing_tetrahedron() {
    let mut pts = random_points(3000, 6);
    pts.extend(cube_corners());
    let dt = check(&pts, 0);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let start = dt.any_tet();
    for _ in 0..500 {
        let p: [f64; 3] = std::array::from_fn(|_| rng.random::<f64>());
        let t = dt.locate(&p, start).expect("inside the super tetrahedron");
        let c = dt.corners(t);
        for i in 0..4 {
            let mut q = [c[0], c[1], c[2], c[3]];
            q[i] = p;
            assert!(orient(&q[0], &q[1], &q[2], &q[3]) >= 0.0);
        }
    }
    // Vertices themselves and points on faces.
    for v in [0usize, 10, 100] {
        let t = dt.locate(&pts[v], start).unwrap();
        assert!(dt.vertices(t).contains(&dt.representative(v)));
    }
    assert!(dt.locate(&[1e30, 0.0, 0.0], start).is_none());
}
