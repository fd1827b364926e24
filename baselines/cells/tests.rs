//! Unit tests of the cell decomposition: degenerate scenes first, then the adjacency walk
//! against a brute-force face test, then parameters.

use super::connect::connect;
use super::subdivide::{Frame, IBox, Label, Leaf, Node, Subdivision, LEAF, N};
use super::*;
use crate::scene::parse_scene_toml;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn scene(obstacles: &str, object: &str, bounds: &str) -> Scene {
    let text = format!(
        "name = \"unit\"\nbounds = {bounds}\n[cover]\nobstacle_radius = 1.0\nobject_radius = 1.0\n\
         {obstacles}\n[object]\ndiscs = {object}\n"
    );
    parse_scene_toml(&text, "unit.toml").expect("test scene parses")
}

fn given(pairs: &[(&str, &str)]) -> BTreeMap<String, String> {
    pairs
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn build(s: &Scene, pairs: &[(&str, &str)]) -> CellSolution {
    CellMethod::default()
        .prepare_cells(s, &given(pairs))
        .expect("prepares")
        .build_cells(1)
        .expect("builds")
}

#[test]
fn no_obstacles_is_one_free_unbounded_leaf() {
    let s = scene(
        "",
        "[[0.0, 0.0, 1.0], [2.0, 0.0, 1.0]]",
        "[0.0, 0.0, 10.0, 10.0]",
    );
    let sol = build(&s, &[]);
    assert_eq!(sol.sub.leaves.len(), 1);
    assert_eq!(sol.label_counts(), (0, 1, 0));
    let loc = sol.locate(&Pose::new(5.0, 5.0, 1.0));
    assert_eq!(loc, Location::Component(sol.comps.infinity as usize));
    assert!(!sol.component(sol.comps.infinity as usize).bounded);
    assert_eq!(sol.comps.count, 1);
}

#[test]
fn single_disc_object_never_splits_theta() {
    // rho = 0: rotation changes nothing, so theta is never split.
    let s = scene(
        "[[obstacle]]\ndiscs = [[5.0, 5.0, 1.0]]",
        "[[0.0, 0.0, 1.0]]",
        "[0.0, 0.0, 10.0, 10.0]",
    );
    let sol = build(&s, &[("min_cell", "0.2")]);
    assert!(sol
        .sub
        .leaves
        .iter()
        .all(|l| l.b.lo[2] == 0 && l.b.hi[2] == N));
    // Inside the obstacle disc (distance < 2 from its centre) is FULL near the centre.
    assert_eq!(sol.locate(&Pose::new(5.0, 5.0, 0.3)), Location::Collision);
    assert!(
        !sol.component(match sol.locate(&Pose::new(1.0, 1.0, 0.0)) {
            Location::Component(c) => c,
            Location::Collision => panic!("free pose in collision"),
        })
        .bounded
    );
}

#[test]
fn poses_outside_the_box_escape() {
    let s = scene(
        "[[obstacle]]\ndiscs = [[5.0, 5.0, 1.0]]",
        "[[0.0, 0.0, 1.0], [1.0, 0.0, 1.0]]",
        "[0.0, 0.0, 10.0, 10.0]",
    );
    let sol = build(&s, &[("min_cell", "0.5")]);
    let inf = Location::Component(sol.comps.infinity as usize);
    assert_eq!(sol.locate(&Pose::new(-100.0, 5.0, 0.0)), inf);
    assert_eq!(sol.locate(&Pose::new(5.0, 1e6, -3.0)), inf);
}

#[test]
fn poses_on_cell_boundaries_and_the_seam_are_located() {
    let s = scene(
        "[[obstacle]]\ndiscs = [[5.0, 5.0, 1.0]]",
        "[[0.0, 0.0, 1.0], [1.0, 0.0, 1.0]]",
        "[0.0, 0.0, 10.0, 10.0]",
    );
    let sol = build(&s, &[("min_cell", "0.3")]);
    // Exact split planes (the box centre, theta = 0, pi, 2 pi) must not fall between leaves.
    let f = sol.sub.frame;
    let cx = 0.5 * (f.coord(0, 0) + f.max(0));
    for th in [0.0, std::f64::consts::PI, TAU, -TAU, 1e-300, TAU - 1e-16] {
        assert_eq!(sol.locate(&Pose::new(cx, 5.0, th)), Location::Collision);
        let far = sol.locate(&Pose::new(cx, f.coord(1, 0) + 0.1, th));
        assert_eq!(far, Location::Component(sol.comps.infinity as usize));
    }
}

/// A random subdivision with random labels, for checking the adjacency walk.
fn random_subdivision(seed: u64, leaves_wanted: usize) -> Subdivision {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut nodes = vec![Node {
        link: 0,
        kind: LEAF,
    }];
    let mut open: Vec<(u32, IBox)> = vec![(0, IBox::ROOT)];
    let mut leaves = Vec::new();
    while !open.is_empty() {
        let k = rng.random_range(0..open.len());
        let (id, b) = open.swap_remove(k);
        let total = open.len() + leaves.len() + 1;
        let split = total < leaves_wanted && (total < 40 || rng.random_bool(0.8));
        if split {
            let a = rng.random_range(0..3usize);
            let first = nodes.len() as u32;
            nodes[id as usize] = Node {
                link: first,
                kind: a as u8,
            };
            nodes.push(Node {
                link: 0,
                kind: LEAF,
            });
            nodes.push(Node {
                link: 0,
                kind: LEAF,
            });
            let (lo, hi) = b.split(a);
            open.push((first, lo));
            open.push((first + 1, hi));
        } else {
            let label = match rng.random_range(0..10) {
                0..=3 => Label::Full,
                4..=6 => Label::Mixed,
                _ => Label::Free,
            };
            nodes[id as usize] = Node {
                link: leaves.len() as u32,
                kind: LEAF,
            };
            leaves.push(Leaf { b, label });
        }
    }
    Subdivision {
        frame: Frame::new(0.0, 0.0, 1.0, 1.0),
        nodes,
        leaves,
        depth: 0,
        mixed_at_min: 0,
    }
}

fn brute_face_adjacent(a: &IBox, b: &IBox) -> bool {
    (0..3).any(|axis| {
        let others = (0..3).filter(|&o| o != axis).all(|o| a.open_overlap(b, o));
        let meet = a.hi[axis] == b.lo[axis]
            || b.hi[axis] == a.lo[axis]
            || (axis == 2 && ((a.hi[2] == N && b.lo[2] == 0) || (b.hi[2] == N && a.lo[2] == 0)));
        others && meet
    })
}

#[test]
fn adjacency_walk_matches_brute_force_faces() {
    for seed in 0..12u64 {
        let sub = random_subdivision(seed, 300);
        let comps = connect(&sub);
        let n = sub.leaves.len();
        let mut uf = UnionFind::new(n + 1);
        let mut pairs = 0usize;
        for i in 0..n {
            let li = &sub.leaves[i];
            if li.label == Label::Full {
                continue;
            }
            if li.b.touches_xy_boundary() {
                uf.union(i as u32, n as u32);
            }
            for j in (i + 1)..n {
                let lj = &sub.leaves[j];
                if lj.label != Label::Full && brute_face_adjacent(&li.b, &lj.b) {
                    pairs += 1;
                    uf.union(i as u32, j as u32);
                }
            }
        }
        assert!(pairs > 0, "seed {seed}: no adjacency exercised");
        // The walk may meet a pair twice (a leaf spanning the whole theta range meets itself
        // across the seam), never fewer.
        assert!(
            comps.adjacencies >= pairs,
            "seed {seed}: {} < {pairs}",
            comps.adjacencies
        );
        let inf_root = uf.find(n as u32);
        for i in 0..n {
            if sub.leaves[i].label == Label::Full {
                assert_eq!(comps.of_leaf[i], NO_COMPONENT);
                continue;
            }
            assert_eq!(
                comps.of_leaf[i] == comps.infinity,
                uf.find(i as u32) == inf_root,
                "seed {seed}, leaf {i}: infinity"
            );
            for j in 0..i {
                if sub.leaves[j].label == Label::Full {
                    continue;
                }
                assert_eq!(
                    comps.of_leaf[i] == comps.of_leaf[j],
                    uf.find(i as u32) == uf.find(j as u32),
                    "seed {seed}: leaves {i}, {j}"
                );
            }
        }
    }
}

#[test]
fn seam_joins_top_and_bottom() {
    // Root split on theta only: two leaves [0, pi] and [pi, 2 pi] that meet twice.
    let nodes = vec![
        Node { link: 1, kind: 2 },
        Node {
            link: 0,
            kind: LEAF,
        },
        Node {
            link: 1,
            kind: LEAF,
        },
    ];
    let (lo, hi) = IBox::ROOT.split(2);
    let mut sub = Subdivision {
        frame: Frame::new(0.0, 0.0, 1.0, 1.0),
        nodes,
        leaves: vec![
            Leaf {
                b: lo,
                label: Label::Mixed,
            },
            Leaf {
                b: hi,
                label: Label::Mixed,
            },
        ],
        depth: 2,
        mixed_at_min: 0,
    };
    assert_eq!(connect(&sub).adjacencies, 2);
    sub.leaves[0].label = Label::Full;
    assert_eq!(connect(&sub).adjacencies, 0);
}

#[test]
fn unknown_parameter_names_the_key() {
    let s = scene("", "[[0.0, 0.0, 1.0]]", "[0.0, 0.0, 10.0, 10.0]");
    let e = CellMethod::default()
        .prepare(&s, &given(&[("min_cel", "0.1")]))
        .err()
        .expect("unknown key fails")
        .to_string();
    assert!(e.contains("min_cel") && e.contains("min_cell"), "{e}");
    let e = CellMethod::default()
        .prepare(&s, &given(&[("geometry", "boxes")]))
        .err()
        .expect("bad geometry fails")
        .to_string();
    assert!(e.contains("geometry") && e.contains("boxes"), "{e}");
    let e = CellMethod::default()
        .prepare(&s, &given(&[("min_cell", "-1")]))
        .err()
        .expect("negative min_cell fails")
        .to_string();
    assert!(e.contains("min_cell") && e.contains("-1"), "{e}");
}

#[test]
fn max_cells_refuses_naming_the_value() {
    let s = scene(
        "[[obstacle]]\ndiscs = [[5.0, 5.0, 1.0], [2.0, 7.0, 0.5]]",
        "[[0.0, 0.0, 1.0], [1.0, 0.0, 1.0]]",
        "[0.0, 0.0, 10.0, 10.0]",
    );
    let p = CellMethod::default()
        .prepare_cells(&s, &given(&[("min_cell", "0.01"), ("max_cells", "777")]))
        .expect("prepares");
    match p.build_cells(1) {
        Err(Error::Refused { method, reason, .. }) => {
            assert_eq!(method, "cells");
            assert!(reason.contains("max_cells = 777"), "{reason}");
        }
        Err(e) => panic!("wrong error {e}"),
        Ok(_) => panic!("777 cells cannot resolve min_cell = 0.01"),
    }
}

#[test]
fn resolved_params_list_every_key_and_the_default_tolerance() {
    let s = scene("", "[[0.0, 0.0, 1.0]]", "[0.0, 0.0, 10.0, 10.0]");
    let p = CellMethod::default().prepare(&s, &BTreeMap::new()).unwrap();
    let r = p.resolved_params();
    for spec in CellMethod::default().parameters() {
        assert!(r.contains_key(spec.key), "{} missing", spec.key);
    }
    assert_eq!(r["tolerance"], ParamValue::Float(s.tolerance()));
    assert_eq!(r["min_cell"], ParamValue::Float(DEFAULT_MIN_CELL));
}

#[test]
fn bounded_query_agrees_with_the_ball_model() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let obstacles: Vec<crate::geometry::Disc> = (0..300)
        .map(|_| {
            crate::geometry::Disc::new(
                rng.random_range(0.0..100.0),
                rng.random_range(0.0..100.0),
                rng.random_range(0.3..4.0),
            )
        })
        .collect();
    let object = vec![
        crate::geometry::Disc::new(-3.0, 0.0, 1.0),
        crate::geometry::Disc::new(0.0, 0.5, 1.5),
        crate::geometry::Disc::new(3.0, 0.0, 0.7),
    ];
    let model = BallModel::from_discs(obstacles, object);
    let q = BoundedBallQuery::new(&model);
    let mut seen = [0usize; 3];
    for _ in 0..5000 {
        let p = Pose::new(
            rng.random_range(-5.0..105.0),
            rng.random_range(-5.0..105.0),
            rng.random_range(0.0..TAU),
        );
        let cutoff = rng.random_range(0.0..6.0);
        let s = model.signed_distance(&p);
        match q.query(&p, cutoff) {
            Bounded::Above => {
                assert!(s > cutoff, "{p:?}: {s} reported above {cutoff}");
                seen[0] += 1;
            }
            Bounded::AtMost(v) if v < -cutoff => {
                assert!(s <= v + 1e-12, "{p:?}: early {v} but s = {s}");
                seen[1] += 1;
            }
            Bounded::AtMost(v) => {
                assert!((v - s).abs() < 1e-12, "{p:?}: {v} vs {s}");
                seen[2] += 1;
            }
        }
    }
    assert!(seen.iter().all(|&k| k > 200), "{seen:?}");
    // No obstacles: always above.
    let empty = BoundedBallQuery::new(&BallModel::from_discs(
        vec![],
        vec![crate::geometry::Disc::new(0.0, 0.0, 1.0)],
    ));
    assert_eq!(empty.query(&Pose::new(0.0, 0.0, 0.0), 0.0), Bounded::Above);
}
