//! The slice method's whole solve against two floors: a bare spade bulk load of the slice
//! centres it triangulates (after pruning), and of all collision centres (the floor it cannot
//! beat without pruning). Scene: `paper:R=4` when the family loads, else a built-in three-room
//! scene of explicit discs. eps = 0.30 r, one thread. "Whole solve" is what
//! `cagebench solve --no-volumes` times: preparation, build, and every probe's cage query.
//!
//! After the criterion groups, the bench alternates one solve and one pruned-centre bulk load
//! for `RATIO_PAIRS` pairs and prints the medians and their ratio: on a machine whose speed
//! drifts, this ratio is steadier than one taken from two groups measured seconds apart.

use cagebench::geometry::Disc;
use cagebench::method::{cage_verdict, CageVerdict, Solution};
use cagebench::scene::{
    CoverSettings, DesignedTruth, Object, Obstacles, ReferencePoint, Scene, SceneSource,
};
use cagebench::slice::SlicePrepared;
use criterion::{criterion_group, criterion_main, Criterion};
use spade::{DelaunayTriangulation, Point2, Triangulation};
use std::collections::BTreeMap;
use std::hint::black_box;
use std::time::Instant;

/// Alternated (solve, bulk load) pairs of the ratio measurement.
const RATIO_PAIRS: usize = 41;

/// Three rooms in a row behind walls of overlapping discs, with narrow doors.
fn fallback_scene() -> Scene {
    let r_obs = 4.0;
    let mut discs = Vec::new();
    let mut wall = |x0: f64, y0: f64, x1: f64, y1: f64, skip: Option<(f64, f64)>| {
        let len = (x1 - x0).hypot(y1 - y0);
        let n = (len / 2.0).ceil() as usize;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let (x, y) = (x0 + t * (x1 - x0), y0 + t * (y1 - y0));
            if let Some((lo, hi)) = skip {
                if y > lo && y < hi {
                    continue;
                }
            }
            discs.push(Disc::new(x, y, r_obs));
        }
    };
    wall(0.0, 0.0, 180.0, 0.0, None);
    wall(0.0, 60.0, 180.0, 60.0, None);
    wall(0.0, 0.0, 0.0, 60.0, None);
    wall(60.0, 0.0, 60.0, 60.0, Some((26.0, 34.0)));
    wall(120.0, 0.0, 120.0, 60.0, Some((26.0, 34.0)));
    wall(180.0, 0.0, 180.0, 60.0, Some((26.0, 34.0)));
    let bar: Vec<Disc> = (0..5)
        .map(|k| Disc::new(7.5 * k as f64, 0.0, 5.0))
        .collect();
    let obstacles = Obstacles::new(vec![], discs, r_obs);
    let bounds = obstacles.bounds().grown(40.0);
    Scene {
        name: "bench-three-rooms".into(),
        source: SceneSource::File {
            path: "built-in".into(),
        },
        bounds,
        obstacles,
        object: Object::from_input(bar, None, None, ReferencePoint::Enclosing),
        cover: CoverSettings {
            obstacle_radius: r_obs,
            object_radius: 5.0,
        },
        probes: vec![],
        truth: DesignedTruth::default(),
        warnings: vec![],
        known_paths: vec![],
        queries: vec![],
        designed_widths: vec![],
    }
}

fn bulk_load(discs: &[Vec<Disc>]) -> usize {
    discs
        .iter()
        .map(|d| {
            let pts: Vec<Point2<f64>> = d.iter().map(|d| Point2::new(d.x, d.y)).collect();
            DelaunayTriangulation::<Point2<f64>>::bulk_load(pts)
                .expect("finite centres")
                .num_inner_faces()
        })
        .sum()
}

/// One whole solve: prepare, build, locate every probe and give its cage verdict.
fn solve(scene: &Scene, given: &BTreeMap<String, String>) -> usize {
    let p = SlicePrepared::new(scene, given).expect("prepare");
    let sol = p.build_solution(1).expect("build");
    let caged = scene
        .probes
        .iter()
        .filter(|pr| {
            let loc = sol.locate(&pr.pose);
            cage_verdict(&sol, loc) == CageVerdict::Caged
        })
        .count();
    sol.component_count() + caged
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn bench(c: &mut Criterion) {
    let scene = cagebench::families::load_scene("paper:R=4").unwrap_or_else(|_| fallback_scene());
    let name = scene.name.clone();
    let mut given = BTreeMap::new();
    given.insert("eps_frac".to_string(), "0.30".to_string());
    let pruned = SlicePrepared::new(&scene, &given)
        .expect("prepare")
        .all_slice_discs();
    let mut unpruned_given = given.clone();
    unpruned_given.insert("prune".to_string(), "false".to_string());
    let all = SlicePrepared::new(&scene, &unpruned_given)
        .expect("prepare")
        .all_slice_discs();
    let count = |d: &[Vec<Disc>]| d.iter().map(|s| s.len()).sum::<usize>();
    eprintln!(
        "{name}: {} slices, {} centres ({} after pruning)",
        all.len(),
        count(&all),
        count(&pruned)
    );

    let mut g = c.benchmark_group(format!("slice/{name}/eps0.30/1thread"));
    g.sample_size(20);
    g.bench_function("build", |b| b.iter(|| black_box(solve(&scene, &given))));
    g.bench_function("build_unpruned", |b| {
        b.iter(|| {
            let p = SlicePrepared::new(&scene, &unpruned_given).expect("prepare");
            black_box(p.build_solution(1).expect("build").component_count())
        })
    });
    g.bench_function("spade_bulk_load_all_centres", |b| {
        b.iter(|| black_box(bulk_load(&all)))
    });
    g.bench_function("spade_bulk_load_pruned_centres", |b| {
        b.iter(|| black_box(bulk_load(&pruned)))
    });
    g.finish();

    let (mut ts, mut tf) = (Vec::new(), Vec::new());
    for _ in 0..RATIO_PAIRS {
        let t = Instant::now();
        black_box(solve(&scene, &given));
        ts.push(t.elapsed().as_secs_f64() * 1e3);
        let t = Instant::now();
        black_box(bulk_load(&pruned));
        tf.push(t.elapsed().as_secs_f64() * 1e3);
    }
    let (ms, mf) = (median(&mut ts), median(&mut tf));
    eprintln!(
        "{name}: alternated {RATIO_PAIRS} pairs: solve median {ms:.2} ms, pruned-centre bulk load \
         median {mf:.2} ms, ratio {:.2}",
        ms / mf
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
