//! Temporary experiment (to be deleted).
use cagebench::families::load_scene;
use cagebench::geometry::{Disc, Polygon, P2, V2};
use cagebench::solve::{method, solve, SolveOptions};
use std::collections::BTreeMap;

fn fixed_cover(polygon: &Polygon, r: f64) -> Vec<Disc> {
    let clearance = r * (1.0 + 1e-6);
    let place = clearance * (1.0 + 1e-9);
    let step = 0.5 * r;
    let mut cand: Vec<P2> = Vec::new();
    let v = polygon.vertices();
    let n = v.len();
    for i in 0..n {
        let a = v[i];
        let b = v[(i + 1) % n];
        let c = v[(i + 2) % n];
        let d = b - a;
        let len = d.norm();
        let normal = V2::new(-d.y, d.x) / len;
        let e = c - b;
        let n2 = V2::new(-e.y, e.x) / e.norm();
        if d.x * e.y - d.y * e.x > 0.0 {
            cand.push(b + (normal + n2) * (place / (1.0 + normal.dot(&n2))));
        }
        let k = (len / step).ceil().max(1.0) as usize;
        for s in 0..=k {
            cand.push(a + d * (s as f64 / k as f64) + normal * place);
        }
    }
    let bb = polygon.bounds();
    let dx = 3f64.sqrt() * r;
    let dy = 1.5 * r;
    let rows = ((bb.height() / dy).floor() as usize) + 1;
    let cols = ((bb.width() / dx).floor() as usize) + 2;
    for row in 0..rows {
        let y = bb.ymin + row as f64 * dy + 0.5 * (bb.height() - (rows - 1) as f64 * dy);
        let shift = if row % 2 == 1 { 0.5 * dx } else { 0.0 };
        for col in 0..cols {
            cand.push(P2::new(bb.xmin + shift + col as f64 * dx, y));
        }
    }
    let mut kept: Vec<P2> = Vec::new();
    for p in cand {
        if !polygon.contains(&p) || polygon.boundary_distance(&p) < clearance {
            continue;
        }
        if kept.iter().any(|q| (q - p).norm() < 0.25 * r) {
            continue;
        }
        kept.push(p);
    }
    kept.into_iter().map(|p| Disc::new(p.x, p.y, r)).collect()
}

fn run(fixed: bool) {
    let m = method("slice").unwrap();
    for big_r in [15.0, 10.0, 4.0] {
        let mut scene = load_scene(&format!("paper:R={big_r}")).unwrap();
        if fixed {
            let mut discs = scene.obstacles.explicit_discs.clone();
            for p in &scene.obstacles.polygons {
                discs.extend(fixed_cover(p, big_r));
            }
            scene.obstacles.discs = discs;
        }
        for e in ["0.30", "0.33", "0.37", "0.40", "0.43"] {
            let mut g = BTreeMap::new();
            g.insert("mode".to_string(), "paper".to_string());
            g.insert("eps_frac".to_string(), e.to_string());
            let opts = SolveOptions { threads: 2, volumes: false };
            let run = solve(&scene, m.as_ref(), &g, &opts).unwrap();
            let comps: Vec<String> = run.report.probes.iter().map(|p| format!("{}:{:?}", p.name, p.component)).collect();
            println!("PAT fixed={fixed} R={big_r} discs={} eps={e} components={} {}", scene.obstacles.discs.len(), run.report.components_found, comps.join(" "));
        }
    }
}
#[test]
fn paper_pattern() { run(false); }
#[test]
fn paper_pattern_fixed() { run(true); }
