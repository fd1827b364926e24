//! Ball-model interchange: the JSON export reloads to the same ball model and the same verdicts;
//! the plain text parses back to bit-identical numbers; bad JSON gives field errors.

use cagebench::families::load_scene;
use cagebench::geometry::Disc;
use cagebench::interop::export::{export_json, export_txt, load_scene_json};
use cagebench::scene::Scene;
use cagebench::solve::{methods, solve, SolveOptions};
use cagebench::Error;
use std::collections::BTreeMap;

fn bits(d: &[Disc]) -> Vec<[u64; 3]> {
    d.iter()
        .map(|d| [d.x.to_bits(), d.y.to_bits(), d.r.to_bits()])
        .collect()
}

fn paper() -> Scene {
    load_scene("paper:R=4").unwrap()
}

#[test]
fn json_round_trip_same_ball_model_and_verdicts() {
    let a = paper();
    let text = export_json(&a).unwrap();
    let b = load_scene_json(&text, "paper.json").unwrap();
    assert!(!a.obstacles.discs.is_empty());
    assert_eq!(bits(&a.obstacles.discs), bits(&b.obstacles.discs));
    assert_eq!(
        bits(&a.obstacles.explicit_discs),
        bits(&b.obstacles.explicit_discs)
    );
    assert_eq!(a.obstacles.cover_counts, b.obstacles.cover_counts);
    assert_eq!(a.obstacles.polygons, b.obstacles.polygons);
    assert_eq!(bits(&a.object.discs), bits(&b.object.discs));
    assert_eq!(a.object.polygon, b.object.polygon);
    assert_eq!(a.object.origin_in_input, b.object.origin_in_input);
    assert_eq!(a.probes, b.probes);
    assert_eq!(a.truth, b.truth);
    assert_eq!(a.bounds, b.bounds);
    assert_eq!(a.cover, b.cover);
    assert_eq!(a.name, b.name);
    // Exporting the reloaded scene gives the same text up to its source.
    let again = export_json(&b).unwrap();
    let strip = |t: &str| {
        let mut v: serde_json::Value = serde_json::from_str(t).unwrap();
        v.as_object_mut().unwrap().remove("source");
        v
    };
    assert_eq!(strip(&text), strip(&again));

    let all = methods();
    let slice = all.iter().find(|m| m.name() == "slice").unwrap();
    let opts = SolveOptions {
        volumes: false,
        ..Default::default()
    };
    let ra = solve(&a, slice.as_ref(), &BTreeMap::new(), &opts)
        .unwrap()
        .report;
    let rb = solve(&b, slice.as_ref(), &BTreeMap::new(), &opts)
        .unwrap()
        .report;
    assert_eq!(ra.components_found, rb.components_found);
    let verdicts = |r: &cagebench::solve::Report| {
        r.pairs
            .iter()
            .map(|p| (p.a.clone(), p.b.clone(), p.verdict))
            .collect::<Vec<_>>()
    };
    assert!(!ra.pairs.is_empty());
    assert_eq!(verdicts(&ra), verdicts(&rb));
    let cages = |r: &cagebench::solve::Report| {
        r.probes
            .iter()
            .map(|p| (p.name.clone(), p.verdict))
            .collect::<Vec<_>>()
    };
    assert_eq!(cages(&ra), cages(&rb));
}

fn parse_block<'a>(lines: &mut impl Iterator<Item = &'a str>, head: &str) -> Vec<Vec<&'a str>> {
    let first = lines.next().unwrap();
    let (h, n) = first.split_once(' ').unwrap();
    assert_eq!(h, head);
    let n: usize = n.parse().unwrap();
    (0..n)
        .map(|_| lines.next().unwrap().split_whitespace().collect())
        .collect()
}

#[test]
fn txt_round_trips_bit_exactly() {
    let s = paper();
    let text = export_txt(&s);
    let mut lines = text.lines();
    let num = |t: &str| t.parse::<f64>().unwrap().to_bits();
    let obs = parse_block(&mut lines, "obstacles");
    assert_eq!(obs.len(), s.obstacles.discs.len());
    for (l, d) in obs.iter().zip(&s.obstacles.discs) {
        assert_eq!(l.len(), 3);
        assert_eq!(
            [num(l[0]), num(l[1]), num(l[2])],
            [d.x.to_bits(), d.y.to_bits(), d.r.to_bits()]
        );
    }
    let obj = parse_block(&mut lines, "object");
    assert_eq!(obj.len(), s.object.discs.len());
    for (l, d) in obj.iter().zip(&s.object.discs) {
        assert_eq!(
            [num(l[0]), num(l[1]), num(l[2])],
            [d.x.to_bits(), d.y.to_bits(), d.r.to_bits()]
        );
    }
    let probes = parse_block(&mut lines, "probes");
    assert_eq!(probes.len(), s.probes.len());
    assert!(!probes.is_empty());
    for (l, p) in probes.iter().zip(&s.probes) {
        assert_eq!(l[0], p.name);
        let pose = [num(l[1]), num(l[2]), num(l[3])];
        assert_eq!(
            pose,
            [
                p.pose.x.to_bits(),
                p.pose.y.to_bits(),
                p.pose.theta.to_bits()
            ]
        );
    }
    assert!(lines.next().is_none());
}

fn problems(text: &str) -> Vec<cagebench::error::FieldProblem> {
    match load_scene_json(text, "bad.json") {
        Err(Error::Invalid { file, problems }) => {
            assert_eq!(file, "bad.json");
            problems
        }
        other => panic!("expected Invalid, got {:?}", other.map(|s| s.name)),
    }
}

#[test]
fn bad_json_is_refused_with_field_and_value() {
    match load_scene_json("{ not json", "bad.json") {
        Err(e @ Error::Parse { .. }) => assert!(e.to_string().contains("bad.json")),
        other => panic!("expected Parse, got {:?}", other.map(|s| s.name)),
    }
    let good: serde_json::Value = serde_json::from_str(&export_json(&paper()).unwrap()).unwrap();
    // A non-positive cover disc radius.
    let mut v = good.clone();
    v["obstacles"]["discs"][0][2] = serde_json::json!(-1.0);
    let p = problems(&v.to_string());
    assert!(
        p.iter()
            .any(|p| p.field == "obstacles.discs[0][2]" && p.value == "-1"),
        "{p:?}"
    );
    // A non-positive object disc radius.
    let mut v = good.clone();
    v["object"]["discs"][0][2] = serde_json::json!(0.0);
    let p = problems(&v.to_string());
    assert!(p.iter().any(|p| p.field == "object.discs[0][2]"), "{p:?}");
    // A cover disc moved out of its polygon: the ball model would not be inside the obstacles.
    let mut v = good.clone();
    let n = v["obstacles"]["explicit_discs"].as_array().unwrap().len();
    v["obstacles"]["discs"][n][0] = serde_json::json!(-1e6);
    let p = problems(&v.to_string());
    assert!(
        p.iter().any(|p| p.field == format!("obstacles.discs[{n}]")),
        "{p:?}"
    );
    // Cover counts that do not add up.
    let mut v = good.clone();
    v["obstacles"]["discs"].as_array_mut().unwrap().pop();
    let p = problems(&v.to_string());
    assert!(p.iter().any(|p| p.field == "obstacles.discs"), "{p:?}");
    // A probe outside the bounds, and an unknown field.
    let mut v = good.clone();
    v["probes"][0]["x"] = serde_json::json!(1e9);
    let p = problems(&v.to_string());
    assert!(p.iter().any(|p| p.field == "probes[0]"), "{p:?}");
    let mut v = good;
    v["extra"] = serde_json::json!(1);
    assert!(matches!(
        load_scene_json(&v.to_string(), "bad.json"),
        Err(Error::Parse { .. })
    ));
}

#[test]
fn strings_with_numbers_and_escapes_survive() {
    let mut v: serde_json::Value = serde_json::from_str(&export_json(&paper()).unwrap()).unwrap();
    let tricky = "x \"3.5\" -1e9 \\ \u{1}7 [1, 2]";
    v["name"] = serde_json::json!(tricky);
    v["probes"][0]["name"] = serde_json::json!("-2");
    let s = load_scene_json(&v.to_string(), "t.json").unwrap();
    assert_eq!(s.name, tricky);
    assert_eq!(s.probes[0].name, "-2");
    // Numbers in exponent form and negative zero keep their exact value.
    v["probes"][0]["theta"] = serde_json::json!(-0.0);
    let text = v.to_string();
    assert!(text.contains("\"theta\":-0.0"));
    let text = text.replacen("\"theta\":-0.0", "\"theta\":-0e0", 1);
    assert!(text.contains("\"theta\":-0e0"));
    let s = load_scene_json(&text, "t.json").unwrap();
    assert_eq!(s.probes[0].pose.theta.to_bits(), (-0.0f64).to_bits());
}

/// Designed passage widths survive the JSON round trip, and bad ones are refused by field.
#[test]
fn designed_widths_round_trip_and_bad_ones_are_refused() {
    let scene = load_scene("corridor:kappa=0.5").unwrap();
    assert!(!scene.designed_widths.is_empty());
    let text = export_json(&scene).unwrap();
    let back = load_scene_json(&text, "c.json").unwrap();
    assert_eq!(back.designed_widths, scene.designed_widths);
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["designed_widths"][0]["a"] = serde_json::json!("nowhere");
    v["designed_widths"][0]["width"] = serde_json::json!(-1.0);
    let p = problems(&v.to_string());
    assert!(
        p.iter()
            .any(|p| p.field == "designed_widths[0].a" && p.value == "nowhere"),
        "{p:?}"
    );
    assert!(
        p.iter()
            .any(|p| p.field == "designed_widths[0].width" && p.value == "-1"),
        "{p:?}"
    );
}
