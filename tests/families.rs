//! Generated scene families and shipped scene files: determinism, parameter errors, free
//! probes, covers strictly inside their polygons, designed truth on simple cases (with
//! certified witness paths checked here, independently of the library's collision code),
//! TOML round trips.

use cagebench::collision::BallModel;
use cagebench::families::{families, load_scene};
use cagebench::geometry::{Disc, Polygon, Pose, P2};
use cagebench::scene::{parse_scene_toml, Scene};
use std::f64::consts::{PI, TAU};

// ---------- independent geometry helpers ----------

fn seg_dist(p: &P2, a: &P2, b: &P2) -> f64 {
    let ab = b - a;
    let l2 = ab.norm_squared();
    let t = if l2 == 0.0 {
        0.0
    } else {
        ((p - a).dot(&ab) / l2).clamp(0.0, 1.0)
    };
    (p - (a + ab * t)).norm()
}

fn cross(o: &P2, a: &P2, b: &P2) -> f64 {
    (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
}

/// Closed segments ab and cd meet (collinear pairs by overlap of their extents).
fn proper_cross(a: &P2, b: &P2, c: &P2, d: &P2) -> bool {
    let (d1, d2) = (cross(a, b, c), cross(a, b, d));
    let (d3, d4) = (cross(c, d, a), cross(c, d, b));
    if d1 == 0.0 && d2 == 0.0 {
        let overlap = |p: f64, q: f64, r: f64, s: f64| p.min(q) <= r.max(s) && r.min(s) <= p.max(q);
        return overlap(a.x, b.x, c.x, d.x) && overlap(a.y, b.y, c.y, d.y);
    }
    d1 * d2 <= 0.0 && d3 * d4 <= 0.0
}

fn inside(poly: &[P2], p: &P2) -> bool {
    let mut c = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) {
            c = !c;
        }
    }
    c
}

fn edges(poly: &[P2]) -> impl Iterator<Item = (P2, P2)> + '_ {
    (0..poly.len()).map(move |i| (poly[i], poly[(i + 1) % poly.len()]))
}

/// Separation of the object polygon at a pose from every obstacle (polygons and explicit
/// discs): 0 when touching, crossing or nested.
fn clearance(scene: &Scene, pose: &Pose) -> f64 {
    let obj: Vec<P2> = scene
        .object
        .polygon
        .as_ref()
        .expect("family objects have polygons")
        .vertices()
        .iter()
        .map(|v| pose.apply(v))
        .collect();
    let mut best = f64::INFINITY;
    for poly in &scene.obstacles.polygons {
        let ob: Vec<P2> = poly.vertices().to_vec();
        if inside(&ob, &obj[0]) || inside(&obj, &ob[0]) {
            return 0.0;
        }
        for (a, b) in edges(&obj) {
            for (c, d) in edges(&ob) {
                if proper_cross(&a, &b, &c, &d) {
                    return 0.0;
                }
                best = best
                    .min(seg_dist(&a, &c, &d))
                    .min(seg_dist(&b, &c, &d))
                    .min(seg_dist(&c, &a, &b))
                    .min(seg_dist(&d, &a, &b));
            }
        }
    }
    for d in &scene.obstacles.explicit_discs {
        let c = d.center();
        if inside(&obj, &c) {
            return 0.0;
        }
        let e = edges(&obj)
            .map(|(a, b)| seg_dist(&c, &a, &b))
            .fold(f64::INFINITY, f64::min);
        best = best.min((e - d.r).max(0.0));
    }
    best
}

fn poly_radius(scene: &Scene) -> f64 {
    scene
        .object
        .polygon
        .as_ref()
        .unwrap()
        .vertices()
        .iter()
        .map(|v| v.coords.norm())
        .fold(0.0, f64::max)
}

/// A witness path for the polygons: consecutive poses `a, b` must satisfy
/// `motion(a, b) < clr(a) + clr(b)` (METHOD.md section 6), with a safety factor.
fn path_is_free(scene: &Scene, path: &[Pose]) -> bool {
    let rho = poly_radius(scene);
    let mut prev: Option<(Pose, f64)> = None;
    for p in path {
        let c = clearance(scene, p);
        if c <= 0.0 {
            return false;
        }
        if let Some((q, cq)) = prev {
            let dth = (q.theta - p.theta).abs();
            let motion =
                ((q.x - p.x).powi(2) + (q.y - p.y).powi(2)).sqrt() + 2.0 * (0.5 * dth).sin() * rho;
            if motion >= 0.9 * (c + cq) {
                return false;
            }
        }
        prev = Some((*p, c));
    }
    true
}

fn lerp_path(a: Pose, b: Pose, steps: usize) -> Vec<Pose> {
    (0..=steps)
        .map(|k| {
            let u = k as f64 / steps as f64;
            Pose::new(
                a.x + u * (b.x - a.x),
                a.y + u * (b.y - a.y),
                a.theta + u * (b.theta - a.theta),
            )
        })
        .collect()
}

fn probe(scene: &Scene, name: &str) -> Pose {
    scene
        .probe(name)
        .unwrap_or_else(|| panic!("no probe {name}"))
        .pose
}

fn defaults() -> Vec<Scene> {
    families()
        .iter()
        .map(|f| load_scene(f.name()).unwrap_or_else(|e| panic!("{}: {e}", f.name())))
        .collect()
}

fn extra_specs() -> Vec<&'static str> {
    vec![
        "paper:R=15",
        "paper:R=10",
        "ring:gaps=3,gap=3,seed=7",
        "ring:gaps=0",
        "corridor:kappa=0.5",
        "ladder:length=10",
        "maze:size=3,seed=5,exits=2",
    ]
}

// ---------- tests ----------

#[test]
fn every_family_builds_with_defaults() {
    let names: Vec<&str> = families().iter().map(|f| f.name()).collect();
    assert_eq!(
        names,
        [
            "paper",
            "ring",
            "corridor",
            "ladder",
            "maze",
            "slot",
            "discfield"
        ]
    );
    for s in defaults() {
        assert!(!s.obstacles.discs.is_empty(), "{}", s.name);
        assert!(!s.probes.is_empty(), "{}", s.name);
        assert!(
            s.warnings.is_empty() || s.name.starts_with("paper"),
            "{}: {:?}",
            s.name,
            s.warnings
        );
    }
    for f in families() {
        for p in f.parameters() {
            assert!(!p.doc.is_empty(), "{}: {}", f.name(), p.key);
        }
    }
}

#[test]
fn same_parameters_same_scene() {
    for spec in [
        "paper",
        "ring:seed=4",
        "corridor",
        "ladder",
        "maze:seed=9,size=5",
    ] {
        let a = serde_json::to_string(&load_scene(spec).unwrap()).unwrap();
        let b = serde_json::to_string(&load_scene(spec).unwrap()).unwrap();
        assert_eq!(a, b, "{spec}");
    }
    // The seed matters where randomness is used.
    let a = serde_json::to_string(&load_scene("maze:seed=1").unwrap()).unwrap();
    let b = serde_json::to_string(&load_scene("maze:seed=2").unwrap()).unwrap();
    assert_ne!(a, b);
}

#[test]
fn parameter_errors_name_key_and_value() {
    for (spec, key, value) in [
        ("paper:R=-1", "R", "-1"),
        ("paper:R=16", "R", "16"),
        ("paper:g12=9.5", "g12", "9.5"),
        ("paper:g34=0", "g34", "0"),
        ("ring:gap=-1", "gap", "-1"),
        ("ring:gaps=40", "gaps", "40"),
        ("ring:gap=7", "gap", "7"),
        ("ring:gaps=12,gap=5", "gaps", "12"),
        ("ring:inner=4", "inner", "4"),
        ("ring:thickness=1", "thickness", "1"),
        ("corridor:kappa=-5", "kappa", "-5"),
        ("corridor:kappa=nan", "kappa", "nan"),
        ("corridor:length=1", "length", "1"),
        ("ladder:a=2", "a", "2"),
        ("ladder:length=0", "length", "0"),
        ("maze:size=0", "size", "0"),
        ("maze:size=65", "size", "65"),
        ("maze:narrow=2", "narrow", "2"),
        ("maze:exits=-1", "exits", "-1"),
        ("paper:nokey=1", "nokey", "1"),
    ] {
        let e = load_scene(spec).expect_err(spec).to_string();
        assert!(e.contains(&format!("`{key}`")), "{spec}: {e}");
        assert!(e.contains(&format!("`{value}`")), "{spec}: {e}");
    }
}

#[test]
fn probes_are_free_and_inside_the_bounds() {
    let mut scenes = defaults();
    scenes.extend(extra_specs().into_iter().map(|s| load_scene(s).unwrap()));
    for s in &scenes {
        let ball = BallModel::new(s);
        let ob = s.obstacles.bounds();
        assert!(
            s.bounds.xmin <= ob.xmin
                && s.bounds.ymin <= ob.ymin
                && s.bounds.xmax >= ob.xmax
                && s.bounds.ymax >= ob.ymax,
            "{}: bounds do not contain the obstacles",
            s.name
        );
        for p in &s.probes {
            assert!(
                s.bounds.contains(p.pose.x, p.pose.y),
                "{} {}",
                s.name,
                p.name
            );
            assert!(
                ball.signed_distance(&p.pose) > 0.0,
                "{} {}: ball model",
                s.name,
                p.name
            );
            // Discs-only families (`slot`): the ball model is the real geometry.
            assert!(
                s.object.polygon.is_none() || clearance(s, &p.pose) > 0.0,
                "{} {}: polygons",
                s.name,
                p.name
            );
        }
    }
}

#[test]
fn every_cover_disc_lies_strictly_inside_its_polygon() {
    let mut scenes = defaults();
    scenes.extend(extra_specs().into_iter().map(|s| load_scene(s).unwrap()));
    for s in &scenes {
        let mut k = s.obstacles.explicit_discs.len();
        assert_eq!(s.obstacles.cover_counts.len(), s.obstacles.polygons.len());
        for (poly, &count) in s.obstacles.polygons.iter().zip(&s.obstacles.cover_counts) {
            let v = poly.vertices();
            for d in &s.obstacles.discs[k..k + count] {
                let c = d.center();
                assert!(
                    inside(v, &c),
                    "{}: centre {c:?} outside its polygon",
                    s.name
                );
                for (a, b) in edges(v) {
                    assert!(
                        seg_dist(&c, &a, &b) > d.r,
                        "{}: disc {d:?} reaches an edge",
                        s.name
                    );
                }
            }
            k += count;
        }
        assert_eq!(k, s.obstacles.discs.len(), "{}", s.name);
        // Object discs inside the object polygon (discs-only families have none).
        let Some(op) = s.object.polygon.as_ref().map(|p| p.vertices().to_vec()) else {
            assert!(s.obstacles.polygons.is_empty(), "{}", s.name);
            continue;
        };
        for d in &s.object.discs {
            assert!(inside(&op, &d.center()));
            assert!(edges(&op).all(|(a, b)| seg_dist(&d.center(), &a, &b) > d.r));
        }
    }
}

#[test]
fn paper_disc_counts_and_truth() {
    let mut counts = Vec::new();
    for big_r in [15, 10, 4] {
        let s = load_scene(&format!("paper:R={big_r}")).unwrap();
        counts.push(s.obstacles.discs.len());
        assert_eq!(s.object.discs.len(), 5);
        assert_eq!(s.truth.regions.len(), 4);
        assert_eq!(s.truth.component_count(), 4);
        assert_eq!(s.truth.region("region4").map(|r| r.bounded), Some(false));
        for k in 1..=3 {
            assert_eq!(
                s.truth.region(&format!("region{k}")).map(|r| r.bounded),
                Some(true)
            );
            assert_eq!(
                s.probes
                    .iter()
                    .filter(|p| p.region.as_deref() == Some(&format!("region{k}")))
                    .count(),
                2
            );
        }
        // Probes of one room are connected: a turn about the room centre.
        for k in 1..=3 {
            let a = probe(&s, &format!("r{k}a"));
            let b = probe(&s, &format!("r{k}b"));
            assert!(path_is_free(&s, &lerp_path(a, b, 400)), "room {k}");
        }
    }
    // A few hundred to about a thousand discs, more for smaller R.
    assert!(counts[0] < counts[1] && counts[1] < counts[2], "{counts:?}");
    assert!(counts[0] >= 50 && counts[2] <= 3000, "{counts:?}");
    // Walls thinner than 2R lose their cover: R = 15 keeps only the outer walls.
    let s15 = load_scene("paper:R=15").unwrap();
    assert_eq!(
        s15.obstacles
            .cover_counts
            .iter()
            .filter(|&&c| c == 0)
            .count(),
        4
    );
    let s10 = load_scene("paper:R=10").unwrap();
    assert_eq!(
        s10.obstacles
            .cover_counts
            .iter()
            .filter(|&&c| c == 0)
            .count(),
        2
    );
}

/// Straight escape along some direction after a turn at the centre, certified by sampling.
fn ring_escape_path(s: &Scene) -> Option<Vec<Pose>> {
    let far = s.bounds.xmax.max(s.bounds.ymax) + poly_radius(s);
    let start = Pose::new(0.0, 0.0, 0.0);
    // The turn in place is common to every direction: checked once, densely (every turn to
    // `alpha` is a prefix of it).
    let spin = lerp_path(start, Pose::new(0.0, 0.0, TAU), 2000);
    if !path_is_free(s, &spin) {
        return None;
    }
    (0..720).map(|k| k as f64 * TAU / 720.0).find_map(|alpha| {
        let turned = Pose::new(0.0, 0.0, alpha);
        let out = Pose::new(far * alpha.cos(), far * alpha.sin(), alpha);
        let leg = lerp_path(turned, out, 4000);
        path_is_free(s, &leg).then(|| {
            let mut path = lerp_path(start, turned, 200);
            path.extend(leg);
            path
        })
    })
}

#[test]
fn ring_truth_on_simple_cases() {
    // Wide gaps: designed to escape, and a certified escape path exists.
    let wide = load_scene("ring:gaps=3,gap=3,seed=7").unwrap();
    assert_eq!(wide.truth.region("inside").map(|r| r.bounded), Some(false));
    assert_eq!(
        wide.truth.regions_connected("inside", "outside"),
        Some(true)
    );
    assert!(ring_escape_path(&wide).is_some());
    // Narrow gaps (default): caged by design, and no straight escape is found.
    let narrow = load_scene("ring").unwrap();
    assert_eq!(narrow.truth.region("inside").map(|r| r.bounded), Some(true));
    assert_eq!(
        narrow.truth.regions_connected("inside", "outside"),
        Some(false)
    );
    assert!(ring_escape_path(&narrow).is_none());
    // The ambiguous band: no truth about the inside.
    let mid = load_scene("ring:gap=2.04").unwrap();
    assert!(mid.truth.region("inside").is_none());
    assert!(mid
        .probes
        .iter()
        .filter(|p| p.name.starts_with("in-"))
        .all(|p| p.region.is_none()));
    // Closed ring.
    let closed = load_scene("ring:gaps=0").unwrap();
    assert_eq!(closed.truth.region("inside").map(|r| r.bounded), Some(true));
}

#[test]
fn corridor_truth_on_simple_cases() {
    let open = load_scene("corridor:kappa=0.5").unwrap();
    assert_eq!(open.truth.regions_connected("left", "right"), Some(true));
    let (a, b) = (probe(&open, "left-a"), probe(&open, "right-a"));
    assert!(path_is_free(&open, &lerp_path(a, b, 4000)));
    let shut = load_scene("corridor:kappa=-0.5").unwrap();
    assert_eq!(shut.truth.regions_connected("left", "right"), Some(false));
    let (a, b) = (probe(&shut, "left-a"), probe(&shut, "right-a"));
    assert!(!path_is_free(&shut, &lerp_path(a, b, 4000)));
    // Within the documented margin the designer claims nothing.
    let tiny = load_scene("corridor:kappa=0.001").unwrap();
    assert!(tiny.truth.regions.is_empty());
    assert!(tiny.probes.iter().all(|p| p.region.is_none()));
}

#[test]
fn ladder_truth_follows_the_bound() {
    assert!((cagebench::families::ladder_bound(6.0, 6.0) - 16.97056).abs() < 1e-4);
    let blocked = load_scene("ladder").unwrap();
    assert_eq!(blocked.truth.regions_connected("legA", "legB"), Some(false));
    let turns = load_scene("ladder:length=10").unwrap();
    assert_eq!(turns.truth.regions_connected("legA", "legB"), Some(true));
    let between = load_scene("ladder:length=14").unwrap();
    assert!(between.truth.region("legA").is_none());
    // Probes within a leg are connected by a straight slide.
    for s in [&blocked, &turns] {
        let a = probe(s, "legA-far");
        let b = probe(s, "legA-near");
        assert!(path_is_free(s, &lerp_path(a, b, 4000)));
        let a = probe(s, "legB-near");
        let b = probe(s, "legB-far");
        assert!(path_is_free(s, &lerp_path(a, b, 4000)));
    }
    // The turning bar: the classical motion of its axis in the L eroded by the half
    // thickness plus a clearance margin m (the axis lies on the chord through the eroded
    // inner corner), checked against the polygons.
    let s = &turns;
    let (a_w, b_w, len, m) = (6.0, 6.0, 10.0, 0.15);
    let hh = 1.02 + m;
    assert!(cagebench::families::ladder_bound(a_w - 2.0 * hh, b_w - 2.0 * hh) > len);
    let corner = P2::new(hh, a_w - hh);
    let mut path = Vec::new();
    for k in 0..=2000 {
        let th = 1e-6 + (PI / 2.0 - 2e-6) * k as f64 / 2000.0;
        let (la, lb) = ((a_w - 2.0 * hh) / th.sin(), (b_w - 2.0 * hh) / th.cos());
        let sc = 0.0f64.clamp(-la + 0.5 * len, lb - 0.5 * len);
        path.push(Pose::new(
            corner.x + sc * th.cos(),
            corner.y + sc * th.sin(),
            th,
        ));
    }
    let first = path[0];
    let last = *path.last().unwrap();
    let mut full = lerp_path(probe(s, "legA-near"), first, 400);
    full.extend(path);
    full.extend(lerp_path(last, probe(s, "legB-near"), 400));
    assert!(path_is_free(s, &full), "turning witness");
}

#[test]
fn maze_truth_from_the_graph() {
    for spec in [
        "maze",
        "maze:size=6,seed=11,narrow=0.5",
        "maze:size=2,exits=0",
    ] {
        let s = load_scene(spec).unwrap();
        for r in &s.truth.regions {
            let n = s
                .probes
                .iter()
                .filter(|p| p.region.as_deref() == Some(r.name.as_str()))
                .count();
            assert_eq!(n, 2, "{spec}: region {}", r.name);
        }
        // Listed regions are distinct components: only the unbounded ones share a class.
        let bounded = s.truth.regions.iter().filter(|r| r.bounded).count();
        let expected = bounded + usize::from(s.truth.regions.iter().any(|r| !r.bounded));
        assert_eq!(s.truth.component_count(), expected, "{spec}");
    }
    let closed = load_scene("maze:size=2,exits=0").unwrap();
    assert_eq!(
        closed.truth.regions.iter().filter(|r| !r.bounded).count(),
        1
    ); // the outside
       // Disc counts scale with size.
    let small = load_scene("maze:size=1").unwrap().obstacles.discs.len();
    let big = load_scene("maze:size=8").unwrap().obstacles.discs.len();
    assert!(small >= 100 && big > 30 * small / 2, "{small} {big}");
}

#[test]
fn maze_rooms_of_one_region_are_joined_by_a_certified_path() {
    // size=1: one room; with exits=1 its two probes and the exit lead outside.
    let s = load_scene("maze:size=1,exits=0").unwrap();
    let r = s
        .truth
        .regions
        .iter()
        .find(|r| r.name != "outside")
        .unwrap();
    let ps: Vec<Pose> = s
        .probes
        .iter()
        .filter(|p| p.region.as_deref() == Some(r.name.as_str()))
        .map(|p| p.pose)
        .collect();
    assert!(path_is_free(&s, &lerp_path(ps[0], ps[1], 2000)));
}

#[test]
fn scene_files_load() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        if !text.contains("[object]") {
            continue; // suite files, not scenes
        }
        let s = load_scene(path.to_str().unwrap()).unwrap_or_else(|e| panic!("{e}"));
        assert!(!s.probes.is_empty());
        let ball = BallModel::new(&s);
        for p in &s.probes {
            assert!(
                ball.signed_distance(&p.pose) > 0.0,
                "{}: {}",
                path.display(),
                p.name
            );
        }
        n += 1;
    }
    assert!(n >= 3, "{n} scene files");
    let two = load_scene(dir.join("two-rooms-narrow-door.toml").to_str().unwrap()).unwrap();
    assert_eq!(two.truth.regions_connected("left", "right"), Some(false));
    let discs = load_scene(dir.join("discs-only.toml").to_str().unwrap()).unwrap();
    assert!(discs.obstacles.polygons.is_empty());
    assert_eq!(discs.obstacles.discs, discs.obstacles.explicit_discs);
    let _ = Disc::new(0.0, 0.0, 1.0);
    let _ = Polygon::rect(0.0, 0.0, 1.0, 1.0);
}

#[test]
fn toml_round_trip_keeps_disc_counts_and_probes() {
    let mut scenes = defaults();
    scenes.push(load_scene("paper:R=15").unwrap());
    scenes.push(
        load_scene(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scenarios/c-cage.toml"
        ))
        .unwrap(),
    );
    for s in scenes {
        let text = toml::to_string(&s.to_scene_file()).unwrap();
        let back =
            parse_scene_toml(&text, "roundtrip.toml").unwrap_or_else(|e| panic!("{}: {e}", s.name));
        assert_eq!(
            back.obstacles.discs.len(),
            s.obstacles.discs.len(),
            "{}",
            s.name
        );
        assert_eq!(back.object.discs.len(), s.object.discs.len(), "{}", s.name);
        assert_eq!(back.probes, s.probes, "{}", s.name);
        assert_eq!(back.truth, s.truth, "{}", s.name);
    }
}
