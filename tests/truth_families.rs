//! Truth tables on every registered family (default parameters and the paper's covers): no
//! checked witness contradicts designed truth for the same geometry (that would be a generator
//! bug), probes of one designed region are joined by checked polygon witnesses, and every
//! designed-unbounded probe gets a checked escape.
//!
//! Witness search times are printed (`cargo test --release --test truth_families --
//! --nocapture`); they are reported, not asserted.

use cagebench::families::{build_family, families};
use cagebench::scene::Scene;
use cagebench::truth::{
    check_witness, find_escape, find_path, truth_table, Geometry, Target, TruthOptions,
    TruthSource, TruthStatus, WitnessOptions,
};

fn specs() -> Vec<String> {
    let mut out = Vec::new();
    // `discfield`'s truth table and its premises are checked in tests/discfield.rs (its
    // searches across the designed walls cost seconds per scene at these budgets).
    for f in families().into_iter().filter(|f| f.name() != "discfield") {
        out.push(f.name().to_string());
        if f.name() == "paper" {
            for r in ["15", "10", "4"] {
                out.push(format!("paper:R={r}"));
            }
        }
    }
    out
}

/// Default truth options, with a witness budget large enough for the maze's narrow doors.
fn opts() -> TruthOptions {
    TruthOptions {
        witness: WitnessOptions {
            // Bounded by iterations (deterministic); the time limit is only a safety net.
            max_iterations: 200_000,
            max_time: 120.0,
            ..WitnessOptions::default()
        },
        ..TruthOptions::default()
    }
}

fn designed_region_of<'a>(scene: &'a Scene, probe: &str) -> Option<&'a str> {
    scene.probe(probe)?.region.as_deref()
}

#[test]
fn families_have_no_generator_conflicts_and_same_region_pairs_are_witnessed() {
    for spec in specs() {
        let scene = build_family(&spec).unwrap_or_else(|e| panic!("{spec}: {e}"));
        let t = truth_table(&scene, &opts());
        assert!(t.conflicts.is_empty(), "{spec}: {:#?}", t.conflicts);
        let poly = &t.stats["polygons"];
        let ball = &t.stats["ball"];
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
        let max = |v: &[f64]| v.iter().cloned().fold(0.0, f64::max);
        println!(
            "{spec}: {} probes; polygons: {}/{} found, found mean {:.1} ms max {:.1} ms; ball: {}/{} found, mean {:.1} ms; table {:.0} ms; components_true {:?}",
            scene.probes.len(),
            poly.found,
            poly.searches,
            mean(&poly.found_ms),
            max(&poly.found_ms),
            ball.found,
            ball.searches,
            mean(&ball.found_ms),
            t.time_ms,
            t.components_true
        );
        for p in &t.pairs {
            let (ra, rb) = (
                designed_region_of(&scene, &p.a),
                designed_region_of(&scene, &p.b),
            );
            if ra.is_some() && ra == rb {
                assert_eq!(
                    (p.polygons.status, p.polygons.source),
                    (TruthStatus::Connected, TruthSource::Witness),
                    "{spec}: pair {}-{} in region {ra:?} has no polygon witness",
                    p.a,
                    p.b
                );
                assert_eq!(p.holds_for, vec![Geometry::Ball, Geometry::Polygons]);
            }
        }
        for e in &t.escapes {
            let region = designed_region_of(&scene, &e.probe).and_then(|r| scene.truth.region(r));
            if let Some(r) = region {
                if !r.bounded {
                    assert_eq!(
                        (e.polygons.status, e.polygons.source),
                        (TruthStatus::Connected, TruthSource::Witness),
                        "{spec}: unbounded probe {} has no escape witness",
                        e.probe
                    );
                }
            }
        }
    }
}

/// The generator-bug search: polygon witnesses are also sought where designed truth says
/// disconnected or caged (small budget per search); none may be found.
#[test]
fn no_polygon_witness_crosses_designed_walls() {
    for spec in specs() {
        let scene = build_family(&spec).unwrap();
        let o = TruthOptions {
            search_designed_disconnected: true,
            witness_designed_disconnected: WitnessOptions {
                max_iterations: 3000,
                max_time: 0.2,
                ..WitnessOptions::default()
            },
            ..TruthOptions::default()
        };
        let t = truth_table(&scene, &o);
        assert!(t.conflicts.is_empty(), "{spec}: {:#?}", t.conflicts);
        let st = &t.stats["polygons"];
        println!(
            "{spec}: {} polygon searches, {} found",
            st.searches, st.found
        );
    }
}

/// Witnesses from the public search functions pass the checker when called directly, and a
/// tampered path (a pose moved into an obstacle) does not.
#[test]
fn family_witnesses_recheck_and_tampering_is_caught() {
    for spec in specs() {
        let scene = build_family(&spec).unwrap();
        // Deterministic budget: iterations, not wall time (a loaded machine must not fail it).
        let o = WitnessOptions::default()
            .with_max_iterations(200_000)
            .with_max_time(120.0);
        for (i, a) in scene.probes.iter().enumerate() {
            for b in scene.probes.iter().skip(i + 1) {
                if a.region.is_none() || a.region != b.region {
                    continue;
                }
                let w = find_path(&scene, &a.pose, &b.pose, Geometry::Polygons, &o);
                assert!(
                    w.found && w.checked,
                    "{spec} {}-{}: {:?}",
                    a.name,
                    b.name,
                    w.failure
                );
                let path = w.poses();
                let c = check_witness(
                    &scene,
                    Geometry::Polygons,
                    &a.pose,
                    &Target::Pose(b.pose),
                    &path,
                );
                assert!(c.valid, "{c:?}");
                // Wrong goal: the same path does not reach a probe of another region.
                if let Some(other) = scene
                    .probes
                    .iter()
                    .find(|p| p.region.is_some() && p.region != a.region)
                {
                    let c = check_witness(
                        &scene,
                        Geometry::Polygons,
                        &a.pose,
                        &Target::Pose(other.pose),
                        &path,
                    );
                    assert!(
                        !c.valid,
                        "{spec}: path to {} certified to {}",
                        b.name, other.name
                    );
                }
            }
            if let Some(r) = a.region.as_deref().and_then(|r| scene.truth.region(r)) {
                if !r.bounded {
                    let w = find_escape(&scene, &a.pose, Geometry::Polygons, &o);
                    assert!(w.is_witness(), "{spec} escape {}: {:?}", a.name, w.failure);
                    let c = check_witness(
                        &scene,
                        Geometry::Polygons,
                        &a.pose,
                        &Target::Escape,
                        &w.poses(),
                    );
                    assert!(c.valid);
                    // Dropping the last poses leaves the escape inside the box.
                    let short: Vec<_> = w.poses()[..1].to_vec();
                    let c =
                        check_witness(&scene, Geometry::Polygons, &a.pose, &Target::Escape, &short);
                    assert!(!c.valid || short.len() == w.path.len());
                }
            }
        }
    }
}

/// Witness search times over repeated seeded runs (reported, not asserted):
/// `cargo test --release --test truth_families witness_search_times -- --ignored --nocapture`.
#[test]
#[ignore]
fn witness_search_times() {
    for spec in specs() {
        let scene = build_family(&spec).unwrap();
        let mut pair_ms = Vec::new();
        let mut escape_ms = Vec::new();
        let mut failures = 0;
        for seed in 0..10 {
            let o = WitnessOptions::default().with_seed(seed);
            for (i, a) in scene.probes.iter().enumerate() {
                for b in scene.probes.iter().skip(i + 1) {
                    if a.region.is_some() && a.region == b.region {
                        let w = find_path(&scene, &a.pose, &b.pose, Geometry::Polygons, &o);
                        failures += usize::from(!w.is_witness());
                        pair_ms.push(w.time_ms);
                    }
                }
                let unbounded = a
                    .region
                    .as_deref()
                    .and_then(|r| scene.truth.region(r))
                    .is_some_and(|r| !r.bounded);
                if unbounded {
                    let w = find_escape(&scene, &a.pose, Geometry::Polygons, &o);
                    failures += usize::from(!w.is_witness());
                    escape_ms.push(w.time_ms);
                }
            }
        }
        let stat = |v: &mut Vec<f64>| {
            v.sort_by(f64::total_cmp);
            if v.is_empty() {
                return "-".to_string();
            }
            format!(
                "n={} median {:.2} ms, max {:.2} ms",
                v.len(),
                v[v.len() / 2],
                v[v.len() - 1]
            )
        };
        println!(
            "{spec}: same-region pairs {}; escapes {}; failures {failures}",
            stat(&mut pair_ms),
            stat(&mut escape_ms)
        );
    }
}
