//! The delta-filtration's cost (issue 15): a plain slice build against the build with the
//! filtration plus the width bounds of every probe pair and every probe's way out, on
//! `paper:R=4` (tight mode, eps = 0.30 r, one thread). Criterion measures both; then the
//! bench alternates one of each for `RATIO_PAIRS` pairs and prints the medians and their
//! ratio (steadier on a noisy machine than two groups measured seconds apart).
//!
//! The target: the filtration build for all pairs costs at most 1.5x a plain build.

use cagebench::families::load_scene;
use cagebench::geometry::Pose;
use cagebench::slice::SlicePrepared;
use criterion::{criterion_group, criterion_main, Criterion};
use std::collections::BTreeMap;
use std::hint::black_box;
use std::time::Instant;

const RATIO_PAIRS: usize = 41;
const SCENE: &str = "paper:R=4";

fn plain(scene: &cagebench::scene::Scene) {
    let sol = SlicePrepared::new(scene, &BTreeMap::new())
        .expect("prepare")
        .build_solution(1)
        .expect("build");
    black_box(sol);
}

fn filtered(scene: &cagebench::scene::Scene, poses: &[Pose]) {
    let (sol, f) = SlicePrepared::new(scene, &BTreeMap::new())
        .expect("prepare")
        .build_with_filtration(1)
        .expect("build");
    black_box(f.widths(&sol, poses));
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn bench(c: &mut Criterion) {
    let scene = load_scene(SCENE).expect("scene");
    let poses: Vec<Pose> = scene.probes.iter().map(|p| p.pose).collect();
    let mut g = c.benchmark_group("passages");
    g.sample_size(30);
    g.bench_function("plain build", |b| b.iter(|| plain(&scene)));
    g.bench_function("filtration build + all pair widths", |b| {
        b.iter(|| filtered(&scene, &poses))
    });
    g.finish();
    let (mut a, mut f) = (Vec::new(), Vec::new());
    for _ in 0..RATIO_PAIRS {
        let t = Instant::now();
        plain(&scene);
        a.push(t.elapsed().as_secs_f64() * 1e3);
        let t = Instant::now();
        filtered(&scene, &poses);
        f.push(t.elapsed().as_secs_f64() * 1e3);
    }
    let (ma, mf) = (median(a), median(f));
    println!(
        "{SCENE}, {} probes: plain build {ma:.2} ms, filtration + widths {mf:.2} ms (medians of {RATIO_PAIRS} alternated pairs): ratio {:.2}",
        poses.len(),
        mf / ma
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
