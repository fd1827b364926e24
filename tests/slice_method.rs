//! The slice method on scenes built in code: degenerate inputs first, then a ring cage with
//! narrow and wide gaps, checked by the independent checker in `cagebench::slice::check`.

use cagebench::geometry::{Disc, Pose};
use cagebench::method::{cage_verdict, pair_verdict, CageVerdict, Location, PairVerdict, Solution};
use cagebench::scene::Scene;
use cagebench::slice::{build_slice_solution, check, SliceMethod, SliceSolution};
use std::collections::BTreeMap;
use std::f64::consts::TAU;

fn scene(
    name: &str,
    obstacles: Vec<Disc>,
    object: Vec<Disc>,
    probes: Vec<(f64, f64, f64)>,
) -> Scene {
    let poses: Vec<Pose> = probes
        .into_iter()
        .map(|(x, y, t)| Pose::new(x, y, t))
        .collect();
    Scene::discs_only(name, obstacles, object, &poses)
}

fn params(kv: &[(&str, &str)]) -> BTreeMap<String, String> {
    kv.iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn bar(n: usize, r: f64, spacing: f64) -> Vec<Disc> {
    (0..n)
        .map(|k| Disc::new(spacing * k as f64, 0.0, r))
        .collect()
}

/// Every certificate of the solution re-checked independently; panics listing the problems.
fn check_all(sol: &SliceSolution, s: &Scene) {
    let mut problems = Vec::new();
    for k in 0..sol.slice_count() {
        let cells = sol.slice_cells(k).expect("slice rebuilds");
        problems.extend(
            check::check_cells(&cells, 24)
                .into_iter()
                .map(|p| format!("slice {k}: {p}")),
        );
        problems.extend(check::check_holes(sol, k));
    }
    problems.extend(check::check_graph(sol));
    let b = s.bounds.to_array();
    // The build's absolute tolerance (no test here sets `tolerance`): poses closer than that
    // to contact may answer `collision`.
    let tol = SliceMethod::settings(s, &BTreeMap::new())
        .map(|st| st.tol)
        .unwrap_or_else(|_| s.tolerance());
    problems.extend(check::check_collisions(
        sol,
        &s.obstacles.discs,
        &s.object.discs,
        b,
        3000,
        11,
        tol,
    ));
    assert!(
        problems.is_empty(),
        "{} problems, first: {:#?}",
        problems.len(),
        &problems[..problems.len().min(5)]
    );
}

/// A ring of overlapping obstacle discs (radius `r_ring`, centres on a circle of radius
/// `radius`) with `gaps` openings of free width `gap` between disc boundaries.
fn ring(radius: f64, r_ring: f64, gaps: usize, gap: f64) -> Vec<Disc> {
    let gap_angle = 2.0 * ((2.0 * r_ring + gap) / (2.0 * radius)).asin();
    let mut out = Vec::new();
    for g in 0..gaps {
        let a0 = TAU * g as f64 / gaps as f64 + 0.5 * gap_angle;
        let a1 = TAU * (g + 1) as f64 / gaps as f64 - 0.5 * gap_angle;
        let n = (((a1 - a0) * radius) / (0.8 * r_ring)).ceil() as usize;
        for k in 0..=n {
            let a = a0 + (a1 - a0) * k as f64 / n as f64;
            out.push(Disc::new(radius * a.cos(), radius * a.sin(), r_ring));
        }
    }
    out
}

#[test]
fn one_obstacle_disc_one_disc_object() {
    let s = scene(
        "one-disc",
        vec![Disc::new(0.0, 0.0, 2.0)],
        vec![Disc::new(0.0, 0.0, 1.0)],
        vec![(0.0, 0.0, 0.0), (10.0, 0.0, 1.0), (2.5, 0.0, 0.3)],
    );
    for mode in ["tight", "paper"] {
        let sol = build_slice_solution(&s, &params(&[("mode", mode)]), 1).unwrap();
        if mode == "tight" {
            assert_eq!(sol.slice_count(), 1, "rho = 0 needs one slice");
        }
        // The centre is deep inside the collision disc of radius 3 - shrink.
        assert_eq!(sol.locate(&Pose::new(0.0, 0.0, 0.0)), Location::Collision);
        let far = sol.locate(&Pose::new(10.0, 0.0, 1.0));
        assert_eq!(cage_verdict(&sol, far), CageVerdict::MayEscape);
        let near = sol.locate(&Pose::new(3.5, 0.0, 0.3));
        assert_eq!(pair_verdict(far, near), PairVerdict::Unknown);
        check_all(&sol, &s);
    }
}

#[test]
fn collinear_centres() {
    let obstacles: Vec<Disc> = (0..6)
        .map(|k| Disc::new(3.0 * k as f64, 0.0, 1.0))
        .collect();
    let s = scene(
        "collinear",
        obstacles,
        vec![Disc::new(0.0, 0.0, 1.0)],
        vec![],
    );
    let sol = build_slice_solution(&s, &BTreeMap::new(), 2).unwrap();
    assert_eq!(sol.component_count(), 1, "only infinity");
    assert_eq!(sol.locate(&Pose::new(6.0, 0.0, 0.0)), Location::Collision);
    let l = sol.locate(&Pose::new(7.5, 3.0, 0.0));
    assert_eq!(cage_verdict(&sol, l), CageVerdict::MayEscape);
    check_all(&sol, &s);
}

#[test]
fn no_obstacles_and_two_centres() {
    let s = scene("empty", vec![], bar(2, 1.0, 2.0), vec![]);
    let sol = build_slice_solution(&s, &BTreeMap::new(), 1).unwrap();
    let l = sol.locate(&Pose::new(0.0, 0.0, 0.0));
    assert_eq!(cage_verdict(&sol, l), CageVerdict::MayEscape);
    let s = scene(
        "one",
        vec![Disc::new(0.0, 0.0, 1.0)],
        bar(2, 1.0, 2.0),
        vec![],
    );
    let sol = build_slice_solution(&s, &params(&[("mode", "paper")]), 1).unwrap();
    assert_eq!(sol.locate(&Pose::new(1.0, 0.0, 0.0)), Location::Collision);
    check_all(&sol, &s);
}

#[test]
fn duplicate_centres_keep_the_largest_disc() {
    let base = ring(12.0, 1.5, 3, 0.8);
    let mut doubled = base.clone();
    doubled.extend(base.iter().map(|d| Disc::new(d.x, d.y, 0.5 * d.r)));
    let object = bar(5, 1.0, 2.0);
    let a = scene("ring", base, object.clone(), vec![]);
    let b = scene("ring-doubled", doubled, object, vec![]);
    // Unpruned: the doubled scene has unequal radii, which changes the default pruning.
    let none = params(&[("prune", "none")]);
    let sa = build_slice_solution(&a, &none, 1).unwrap();
    let sb = build_slice_solution(&b, &none, 1).unwrap();
    assert_eq!(sa.component_count(), sb.component_count());
    for k in 0..sa.slice_count() {
        assert_eq!(
            sa.slice_discs(k).len(),
            sb.slice_discs(k).len(),
            "slice {k}"
        );
    }
    let inside = Pose::new(0.0, 0.0, 0.4);
    assert_eq!(cage_verdict(&sb, sb.locate(&inside)), CageVerdict::Caged);
    check_all(&sb, &b);
}

#[test]
fn ring_cage_narrow_gaps_are_caged_wide_gaps_may_escape() {
    let object = bar(5, 1.0, 2.0);
    for mode in ["tight", "paper"] {
        for threads in [1, 2] {
            // The bar is 2 thick; its core is 2 (1 - 0.3) = 1.4 thick: gaps of 0.9 hold it.
            let narrow = scene(
                "ring-narrow",
                ring(12.0, 1.5, 4, 0.9),
                object.clone(),
                vec![],
            );
            let p = params(&[("mode", mode)]);
            let sol = build_slice_solution(&narrow, &p, threads).unwrap();
            for (x, y, t) in [(0.0, 0.0, 0.0), (1.0, -2.0, 1.3), (-3.0, 1.0, 4.0)] {
                let l = sol.locate(&Pose::new(x, y, t));
                assert_eq!(
                    cage_verdict(&sol, l),
                    CageVerdict::Caged,
                    "{mode}: ({x},{y},{t})"
                );
            }
            let out = sol.locate(&Pose::new(30.0, 0.0, 0.0));
            assert_eq!(cage_verdict(&sol, out), CageVerdict::MayEscape);
            assert_eq!(
                pair_verdict(sol.locate(&Pose::new(0.0, 0.0, 0.0)), out),
                PairVerdict::Disconnected
            );
            check_all(&sol, &narrow);
            let v = sol
                .volume_bounds(match sol.locate(&Pose::new(0.0, 0.0, 0.0)) {
                    Location::Component(c) => c,
                    Location::Collision => panic!("inside probe in collision"),
                })
                .expect("bounded component has volume bounds");
            // The object turns freely about G inside the disc of radius ~10.5 - 5 around the
            // origin, so the free volume exceeds 2 pi * pi * 4^2 and is below 2 pi * pi * 12^2.
            assert!(v.lower > TAU * std::f64::consts::PI * 16.0, "{v:?}");
            assert!(
                v.lower <= v.upper && v.upper < TAU * std::f64::consts::PI * 144.0,
                "{v:?}"
            );

            let wide = scene("ring-wide", ring(12.0, 1.5, 4, 4.0), object.clone(), vec![]);
            let sol = build_slice_solution(&wide, &p, threads).unwrap();
            let l = sol.locate(&Pose::new(0.0, 0.0, 0.0));
            assert_eq!(cage_verdict(&sol, l), CageVerdict::MayEscape, "{mode}");
            check_all(&sol, &wide);
        }
    }
}

#[test]
fn volume_gap_shrinks_with_finer_slices() {
    let s = scene("ring", ring(12.0, 1.5, 4, 0.9), bar(5, 1.0, 2.0), vec![]);
    let mut gaps = Vec::new();
    for slices in ["42", "84", "168"] {
        let sol = build_slice_solution(
            &s,
            &params(&[("slices", slices), ("volume_refine", "1")]),
            2,
        )
        .unwrap();
        let Location::Component(c) = sol.locate(&Pose::new(0.0, 0.0, 0.0)) else {
            panic!("collision")
        };
        let v = sol.volume_bounds(c).unwrap();
        assert!(v.lower <= v.upper);
        gaps.push(v.upper - v.lower);
    }
    assert!(gaps[2] < gaps[1] && gaps[1] < gaps[0], "{gaps:?}");
}

#[test]
fn unequal_radii_are_checked() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let obstacles: Vec<Disc> = (0..60)
        .map(|_| {
            Disc::new(
                rng.random_range(0.0..40.0),
                rng.random_range(0.0..40.0),
                rng.random_range(0.5..3.0),
            )
        })
        .collect();
    let object = vec![
        Disc::new(0.0, 0.0, 1.0),
        Disc::new(2.0, 0.0, 0.7),
        Disc::new(-1.0, 1.5, 1.3),
    ];
    let s = scene("random", obstacles, object, vec![]);
    for mode in ["tight", "paper"] {
        let sol =
            build_slice_solution(&s, &params(&[("mode", mode), ("eps_frac", "0.5")]), 2).unwrap();
        check_all(&sol, &s);
    }
}

#[test]
fn pruning_keeps_verdicts() {
    // Thick walls of overlapping discs: a 3 x 3 block grid around a room with a narrow door.
    let mut discs = Vec::new();
    for i in 0..40 {
        for j in 0..40 {
            let (x, y) = (i as f64 * 1.5, j as f64 * 1.5);
            let in_room = (10.0..50.0).contains(&x) && (10.0..50.0).contains(&y);
            let door = x >= 50.0 && (29.5..30.5).contains(&y);
            if !in_room && !door {
                discs.push(Disc::new(x, y, 1.2));
            }
        }
    }
    let s = scene("walled", discs, bar(5, 1.0, 2.0), vec![]);
    let b = build_slice_solution(&s, &params(&[("prune", "false")]), 2).unwrap();
    let pb: usize = (0..b.slice_count()).map(|k| b.slice_discs(k).len()).sum();
    let mut kept = Vec::new();
    for rule in ["boundary", "band"] {
        let a = build_slice_solution(&s, &params(&[("prune", rule)]), 2).unwrap();
        let stats = a.stats();
        assert_eq!(stats["prune_applied"], rule);
        let pa: usize = (0..a.slice_count()).map(|k| a.slice_discs(k).len()).sum();
        assert!(pa < pb, "{rule}: pruning dropped nothing: {pa} vs {pb}");
        kept.push(pa);
        if rule == "boundary" {
            // The walls are thick: dropping their inner discs leaves holes, which must go.
            assert!(stats["holes_removed"].as_u64().unwrap() > 0, "{stats}");
        }
        // Room, door, outside, and (boundary rule: its holes are removed) inside the walls, at
        // several orientations. The band rule leaves holes in thick walls, whose points it
        // may place in a free cell instead of `collision`.
        let mut points = vec![(30.0, 30.0), (20.0, 40.0), (80.0, 30.0), (-10.0, 0.0)];
        if rule == "boundary" {
            points.extend([(52.0, 30.0), (5.0, 5.0), (30.0, 55.0)]);
        }
        for (x, y) in points {
            for t in [0.0, 0.7, 1.3, 2.0, 3.1, 4.4, 5.9] {
                let (la, lb) = (a.locate(&Pose::new(x, y, t)), b.locate(&Pose::new(x, y, t)));
                assert_eq!(
                    cage_verdict(&a, la),
                    cage_verdict(&b, lb),
                    "{rule}: ({x},{y},{t})"
                );
            }
        }
        assert_eq!(
            pair_verdict(
                a.locate(&Pose::new(30.0, 30.0, 0.0)),
                a.locate(&Pose::new(20.0, 40.0, 2.0))
            ),
            PairVerdict::Unknown
        );
        assert_eq!(
            cage_verdict(&a, a.locate(&Pose::new(30.0, 30.0, 0.0))),
            CageVerdict::Caged
        );
        check_all(&a, &s);
    }
    // The boundary rule keeps far fewer discs than the band.
    assert!(kept[0] * 2 < kept[1], "{kept:?}");
}

#[test]
fn boundary_pruning_falls_back_to_band_for_unequal_radii() {
    let mut discs = ring(12.0, 1.5, 4, 0.9);
    discs.push(Disc::new(0.0, 14.0, 2.5));
    let s = scene("ring-post", discs, bar(5, 1.0, 2.0), vec![]);
    let a = build_slice_solution(&s, &BTreeMap::new(), 1).unwrap();
    assert_eq!(a.stats()["prune_applied"], "band");
    assert_eq!(
        cage_verdict(&a, a.locate(&Pose::new(0.0, 0.0, 0.0))),
        CageVerdict::Caged
    );
    check_all(&a, &s);
}

#[test]
fn refusals_name_key_and_value() {
    let s = scene("ring", ring(12.0, 1.5, 4, 0.9), bar(5, 1.0, 2.0), vec![]);
    let e = build_slice_solution(&s, &params(&[("eps_frac", "1.2"), ("mode", "paper")]), 1)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("core vanishes"), "{e}");
    let e = build_slice_solution(&s, &params(&[("slices", "2")]), 1)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("core vanishes"), "{e}");
    let e = build_slice_solution(&s, &params(&[("slices", "500"), ("max_slices", "100")]), 1)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("slices") && e.contains("500") && e.contains("100"),
        "{e}"
    );
    let e = build_slice_solution(&s, &params(&[("bogus", "1")]), 1)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("bogus"), "{e}");
    let e = build_slice_solution(&s, &params(&[("mode", "fast")]), 1)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("mode") && e.contains("fast"), "{e}");
}

#[test]
fn slice_view_matches_locate() {
    let s = scene("ring", ring(12.0, 1.5, 4, 0.9), bar(5, 1.0, 2.0), vec![]);
    let sol = build_slice_solution(&s, &BTreeMap::new(), 1).unwrap();
    let v = sol.slice_view(0.7);
    assert!(!v.discs.is_empty() && !v.free_triangles.is_empty() && v.hull.len() >= 3);
    // The centroid of every free triangle not inside a disc locates to its component.
    let mut checked = 0;
    for t in &v.free_triangles {
        let c = [
            (t.p[0][0] + t.p[1][0] + t.p[2][0]) / 3.0,
            (t.p[0][1] + t.p[1][1] + t.p[2][1]) / 3.0,
        ];
        if let Location::Component(id) = sol.locate(&Pose::new(c[0], c[1], 0.7)) {
            assert_eq!(id, t.component);
            checked += 1;
        }
    }
    assert!(checked > 0);
}
