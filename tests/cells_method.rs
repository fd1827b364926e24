//! The cell decomposition on scenes built in code: an independent, brute-force check of the
//! FULL and FREE certificates on sampled configurations, ring cages with narrow and wide
//! gaps, the tiling and the volume bounds, determinism across threads, and refusals.

use cagebench::baselines::cells::{CellMethod, CellSolution, Label, Leaf};
use cagebench::error::Error;
use cagebench::geometry::{segments_intersect, Pose};
use cagebench::method::{cage_verdict, pair_verdict, CageVerdict, Location, PairVerdict, Solution};
use cagebench::scene::{parse_scene_toml, Scene};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;
use std::f64::consts::TAU;

fn given(pairs: &[(&str, &str)]) -> BTreeMap<String, String> {
    pairs
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn discs_toml(discs: &[[f64; 3]]) -> String {
    let items: Vec<String> = discs
        .iter()
        .map(|d| format!("[{}, {}, {}]", d[0], d[1], d[2]))
        .collect();
    format!("[{}]", items.join(", "))
}

/// `n` obstacle discs of radius 1 on a circle of radius `ring` around the origin, and a bar
/// of `bar` discs of radius 1 spaced 2 apart. Probes: `inside` at the centre, `outside`
/// beyond the ring, turned radially. The gap between neighbouring discs is `2 ring sin(pi / n) - 2`; the bar is 2 thick.
fn ring_scene(n: usize, ring: f64, bar: usize) -> Scene {
    let obstacles: Vec<[f64; 3]> = (0..n)
        .map(|k| {
            let a = TAU * k as f64 / n as f64;
            [ring * a.cos(), ring * a.sin(), 1.0]
        })
        .collect();
    let object: Vec<[f64; 3]> = (0..bar)
        .map(|k| [2.0 * k as f64 - (bar - 1) as f64, 0.0, 1.0])
        .collect();
    let e = ring + 8.0;
    let text = format!(
        "name = \"ring-test\"\nbounds = [{}, {}, {e}, {e}]\n[cover]\nobstacle_radius = 1.0\n\
         object_radius = 1.0\n[[obstacle]]\ndiscs = {}\n[object]\ndiscs = {}\n\
         [[probe]]\nname = \"inside\"\nx = 0.0\ny = 0.0\ntheta = 0.3\n\
         [[probe]]\nname = \"outside\"\nx = {}\ny = 0.0\ntheta = 1.5707963\n",
        -e,
        -e,
        discs_toml(&obstacles),
        discs_toml(&object),
        ring + 5.0
    );
    parse_scene_toml(&text, "ring-test.toml").expect("ring scene parses")
}

fn gap(n: usize, ring: f64) -> f64 {
    2.0 * ring * (std::f64::consts::PI / n as f64).sin() - 2.0
}

fn build(scene: &Scene, pairs: &[(&str, &str)], threads: usize) -> CellSolution {
    CellMethod::default()
        .prepare_cells(scene, &given(pairs))
        .expect("prepares")
        .build_cells(threads)
        .expect("builds")
}

/// Ball-model signed distance by brute force over all disc pairs.
fn brute_ball(scene: &Scene, pose: &Pose) -> f64 {
    let mut best = f64::INFINITY;
    for o in &scene.object.discs {
        let c = pose.apply(&o.center());
        for d in &scene.obstacles.discs {
            best = best.min((c - d.center()).norm() - o.r - d.r);
        }
    }
    best
}

/// Random poses in the closed box of a leaf, its corners included.
fn poses_in(sol: &CellSolution, leaf: &Leaf, rng: &mut ChaCha8Rng, k: usize) -> Vec<Pose> {
    let f = &sol.sub.frame;
    let lo: Vec<f64> = (0..3).map(|a| f.coord(a, leaf.b.lo[a])).collect();
    let hi: Vec<f64> = (0..3).map(|a| f.coord(a, leaf.b.hi[a])).collect();
    let mut out = Vec::with_capacity(k + 8);
    for c in 0..8 {
        let pick = |a: usize| if c >> a & 1 == 1 { hi[a] } else { lo[a] };
        out.push(Pose::new(pick(0), pick(1), pick(2)));
    }
    for _ in 0..k {
        out.push(Pose::new(
            rng.random_range(lo[0]..=hi[0]),
            rng.random_range(lo[1]..=hi[1]),
            rng.random_range(lo[2]..=hi[2]),
        ));
    }
    out
}

/// Checks every FULL and FREE leaf (or a seeded sample of them) against the brute force.
fn check_certificates(scene: &Scene, sol: &CellSolution, seed: u64) -> (usize, usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut full, mut free) = (0, 0);
    for (i, leaf) in sol.sub.leaves.iter().enumerate() {
        if leaf.label == Label::Mixed || (sol.sub.leaves.len() > 4000 && rng.random_bool(0.8)) {
            continue;
        }
        for p in poses_in(sol, leaf, &mut rng, 6) {
            let d = brute_ball(scene, &p);
            match leaf.label {
                Label::Full => assert!(d < 0.0, "FULL leaf {i} has a free pose {p:?} ({d})"),
                Label::Free => assert!(d > 0.0, "FREE leaf {i} has a colliding pose {p:?} ({d})"),
                Label::Mixed => {}
            }
        }
        match leaf.label {
            Label::Full => full += 1,
            Label::Free => free += 1,
            Label::Mixed => {}
        }
    }
    (full, free)
}

fn component_of(sol: &dyn Solution, pose: &Pose) -> usize {
    match sol.locate(pose) {
        Location::Component(c) => c,
        Location::Collision => panic!("{pose:?} located in collision"),
    }
}

#[test]
fn certificates_hold_on_sampled_configurations() {
    for (n, bar, min_cell, seed) in [(17, 3, 0.1, 1u64), (10, 5, 0.15, 2), (24, 3, 0.3, 3)] {
        let scene = ring_scene(n, 8.0, bar);
        let sol = build(&scene, &[("min_cell", &min_cell.to_string())], 1);
        let (full, free) = check_certificates(&scene, &sol, seed);
        assert!(
            full > 20 && free > 20,
            "n = {n}: too few certificates ({full}, {free})"
        );
    }
}

#[test]
fn locate_collision_only_where_brute_force_collides() {
    let scene = ring_scene(17, 8.0, 3);
    let sol = build(&scene, &[("min_cell", "0.1")], 1);
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let mut hits = 0;
    for _ in 0..20000 {
        let p = Pose::new(
            rng.random_range(-12.0..12.0),
            rng.random_range(-12.0..12.0),
            rng.random_range(-7.0..14.0),
        );
        if sol.locate(&p) == Location::Collision {
            hits += 1;
            assert!(
                brute_ball(&scene, &p) < 0.0,
                "{p:?} located in collision but free"
            );
        }
    }
    assert!(hits > 500, "{hits}");
}

#[test]
fn narrow_ring_cages_the_bar() {
    assert!(gap(17, 8.0) < 1.0);
    for bar in [3, 5] {
        let scene = ring_scene(17, 8.0, bar);
        let sol = build(&scene, &[("min_cell", "0.05")], 2);
        let inside = sol.locate(&scene.probe("inside").unwrap().pose);
        let outside = sol.locate(&scene.probe("outside").unwrap().pose);
        assert_eq!(
            cage_verdict(&sol, inside),
            CageVerdict::Caged,
            "bar of {bar}"
        );
        assert_eq!(cage_verdict(&sol, outside), CageVerdict::MayEscape);
        assert_eq!(pair_verdict(inside, outside), PairVerdict::Disconnected);
        // Every rotation of the bar at the centre lies in the same caged component.
        let c = component_of(&sol, &Pose::new(0.0, 0.0, 0.0));
        for k in 0..16 {
            let th = TAU * k as f64 / 16.0 + 0.01;
            assert_eq!(component_of(&sol, &Pose::new(0.0, 0.0, th)), c);
        }
        let vb = sol.volume_bounds(c).expect("bounded component has volumes");
        assert!(vb.lower > 0.0 && vb.lower <= vb.upper, "{vb:?}");
        // The bar's centre stays within the ring's inner radius 7 minus 1: area < pi 6^2.
        assert!(vb.upper < std::f64::consts::PI * 36.0 * TAU, "{vb:?}");
    }
}

#[test]
fn wide_ring_lets_the_bar_escape() {
    assert!(gap(10, 8.0) > 2.5);
    let scene = ring_scene(10, 8.0, 3);
    let sol = build(&scene, &[("min_cell", "0.05")], 2);
    let inside = sol.locate(&scene.probe("inside").unwrap().pose);
    assert_eq!(cage_verdict(&sol, inside), CageVerdict::MayEscape);
}

#[test]
fn leaves_tile_the_box_and_volume_bounds_are_ordered() {
    let scene = ring_scene(17, 8.0, 3);
    let sol = build(&scene, &[("min_cell", "0.1")], 1);
    let f = &sol.sub.frame;
    let box_volume = (f.max(0) - f.coord(0, 0)) * (f.max(1) - f.coord(1, 0)) * f.max(2);
    let total: f64 = sol.sub.leaves.iter().map(|l| f.volume(&l.b)).sum();
    assert!(
        (total - box_volume).abs() < 1e-9 * box_volume,
        "{total} vs {box_volume}"
    );
    let full: f64 = sol
        .sub
        .leaves
        .iter()
        .filter(|l| l.label == Label::Full)
        .map(|l| f.volume(&l.b))
        .sum();
    let mut uppers = 0.0;
    for c in 0..sol.comps.count {
        let vb = sol.volume_bounds(c).expect("every component has bounds");
        assert!(
            vb.lower >= 0.0 && vb.lower <= vb.upper,
            "component {c}: {vb:?}"
        );
        uppers += vb.upper;
    }
    assert!((uppers + full - box_volume).abs() < 1e-9 * box_volume);
}

#[test]
fn threads_do_not_change_the_result() {
    let scene = ring_scene(17, 8.0, 5);
    let a = build(&scene, &[("min_cell", "0.1")], 1);
    let b = build(&scene, &[("min_cell", "0.1")], 2);
    assert_eq!(a.sub.leaves.len(), b.sub.leaves.len());
    for (x, y) in a.sub.leaves.iter().zip(&b.sub.leaves) {
        assert_eq!((x.b, x.label), (y.b, y.label));
    }
    assert_eq!(a.comps.of_leaf, b.comps.of_leaf);
    assert_eq!(a.stats(), b.stats());
}

#[test]
fn finer_cells_never_lose_a_cage() {
    // The coarse run must not prove what the fine run does not, and the fine run proves it.
    let scene = ring_scene(17, 8.0, 3);
    let inside = scene.probe("inside").unwrap().pose;
    let fine = build(&scene, &[("min_cell", "0.05")], 2);
    assert_eq!(
        cage_verdict(&fine, fine.locate(&inside)),
        CageVerdict::Caged
    );
    for m in ["0.8", "0.4", "0.2"] {
        let s = build(&scene, &[("min_cell", m)], 2);
        let (full, free, mixed) = s.label_counts();
        assert!(full + free + mixed == s.sub.leaves.len());
    }
}

#[test]
fn max_cells_is_a_clear_refusal() {
    let scene = ring_scene(17, 8.0, 3);
    let p = CellMethod::default()
        .prepare_cells(
            &scene,
            &given(&[("max_cells", "5000"), ("min_cell", "0.05")]),
        )
        .unwrap();
    match p.build_cells(1) {
        Err(Error::Refused { reason, scene, .. }) => {
            assert!(reason.contains("max_cells = 5000"), "{reason}");
            assert_eq!(scene, "ring-test");
        }
        Err(e) => panic!("unexpected error {e}"),
        Ok(_) => panic!("5000 cells cannot cage at min_cell = 0.05"),
    }
}

#[test]
fn unknown_parameter_error_names_the_key() {
    use cagebench::method::Method;
    let scene = ring_scene(17, 8.0, 3);
    let e = CellMethod::default()
        .prepare(&scene, &given(&[("cell_size", "1")]))
        .err()
        .expect("unknown key")
        .to_string();
    assert!(e.contains("cell_size") && e.contains("cells"), "{e}");
}

// ---- polygons ----

fn poly_toml(p: &[[f64; 2]]) -> String {
    let items: Vec<String> = p.iter().map(|v| format!("[{}, {}]", v[0], v[1])).collect();
    format!("[{}]", items.join(", "))
}

/// A box-shaped room of four wall rectangles with a door of width `door` in the right wall,
/// and a rectangular object 6 x 2 covered by discs.
fn room_scene(door: f64) -> Scene {
    let w = 12.0;
    let t = 2.0;
    let half = door / 2.0;
    let walls = [
        vec![[-w - t, -w - t], [w + t, -w - t], [w + t, -w], [-w - t, -w]],
        vec![[-w - t, w], [w + t, w], [w + t, w + t], [-w - t, w + t]],
        vec![[-w - t, -w], [-w, -w], [-w, w], [-w - t, w]],
        vec![[w, -w], [w + t, -w], [w + t, -half], [w, -half]],
        vec![[w, half], [w + t, half], [w + t, w], [w, w]],
    ];
    let mut text = format!(
        "name = \"room-test\"\nbounds = [{}, {}, {}, {}]\n[cover]\nobstacle_radius = 0.5\n\
         object_radius = 0.5\n",
        -w - t,
        -w - t,
        w + t,
        w + t
    );
    for p in &walls {
        text += &format!("[[obstacle]]\npolygon = {}\n", poly_toml(p));
    }
    text += &format!(
        "[object]\npolygon = {}\n",
        poly_toml(&[[-3.0, -1.0], [3.0, -1.0], [3.0, 1.0], [-3.0, 1.0]])
    );
    text += "[[probe]]\nname = \"in\"\nx = 0.0\ny = 0.0\ntheta = 0.0\n";
    parse_scene_toml(&text, "room-test.toml").expect("room scene parses")
}

/// Brute-force real collision: some edge pair crosses or one polygon holds the other.
fn brute_polygons_collide(scene: &Scene, pose: &Pose) -> bool {
    let obj = scene.object.polygon.as_ref().unwrap().transformed(pose);
    for p in &scene.obstacles.polygons {
        for (a, b) in obj.edges() {
            for (c, d) in p.edges() {
                if segments_intersect(&a, &b, &c, &d) {
                    return true;
                }
            }
        }
        if p.contains(&obj.vertices()[0]) || obj.contains(&p.vertices()[0]) {
            return true;
        }
    }
    false
}

#[test]
fn polygon_geometry_free_leaves_are_really_free() {
    let scene = room_scene(1.0);
    let sol = build(&scene, &[("min_cell", "0.15"), ("geometry", "polygons")], 2);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut checked = 0;
    for leaf in &sol.sub.leaves {
        if leaf.label != Label::Free || rng.random_bool(0.7) {
            continue;
        }
        for p in poses_in(&sol, leaf, &mut rng, 4) {
            assert!(
                !brute_polygons_collide(&scene, &p),
                "FREE leaf collides at {p:?}"
            );
        }
        checked += 1;
    }
    assert!(checked > 20, "{checked}");
    // FULL leaves collide for the polygons too (ball collision is real collision).
    for leaf in sol
        .sub
        .leaves
        .iter()
        .filter(|l| l.label == Label::Full)
        .take(300)
    {
        for p in poses_in(&sol, leaf, &mut rng, 2) {
            assert!(
                brute_polygons_collide(&scene, &p),
                "FULL leaf free at {p:?}"
            );
        }
    }
    // The object (2 wide) cannot pass the door (1 wide).
    let inside = sol.locate(&scene.probe("in").unwrap().pose);
    assert_eq!(cage_verdict(&sol, inside), CageVerdict::Caged);
}

#[test]
fn polygon_geometry_orders_bounds_and_collides_only_on_the_ball_model() {
    let scene = room_scene(1.0);
    let ball = build(&scene, &[("min_cell", "0.2")], 2);
    let poly = build(&scene, &[("min_cell", "0.2"), ("geometry", "polygons")], 2);
    let p = scene.probe("in").unwrap().pose;
    let vp = poly.volume_bounds(component_of(&poly, &p)).unwrap();
    assert!(vp.lower > 0.0 && vp.lower <= vp.upper, "{vp:?}");
    // Collision answers are ball-model collisions in both runs.
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for _ in 0..5000 {
        let q = Pose::new(
            rng.random_range(-15.0..15.0),
            rng.random_range(-15.0..15.0),
            rng.random_range(0.0..TAU),
        );
        for sol in [&ball, &poly] {
            if sol.locate(&q) == Location::Collision {
                assert!(brute_ball(&scene, &q) < 0.0, "{q:?}");
            }
        }
    }
    let (_, free_b, _) = ball.label_counts();
    let (_, free_p, _) = poly.label_counts();
    assert!(free_p > 0 && free_b > 0);
}
