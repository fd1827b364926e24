//! Temporary experiment (to be deleted).
use cagebench::families::load_scene;
use cagebench::solve::{method, solve, SolveOptions};
use std::collections::BTreeMap;

#[test]
fn paper_pattern() {
    let m = method("slice").unwrap();
    let extra = std::env::var("PAPER_EXTRA").unwrap_or_default();
    for big_r in [15.0, 10.0, 4.0] {
        let scene = load_scene(&format!("paper:R={big_r}{extra}")).unwrap();
        for e in ["0.30", "0.33", "0.37", "0.40", "0.43"] {
            let mut g = BTreeMap::new();
            g.insert("mode".to_string(), "paper".to_string());
            g.insert("eps_frac".to_string(), e.to_string());
            let opts = SolveOptions { threads: 2, volumes: false };
            let run = solve(&scene, m.as_ref(), &g, &opts).unwrap();
            let comps: Vec<String> = run.report.probes.iter().map(|p| format!("{}:{:?}", p.name, p.component)).collect();
            println!("PAT R={big_r} discs={} eps={e} components={} {}", scene.obstacles.discs.len(), run.report.components_found, comps.join(" "));
        }
    }
}
