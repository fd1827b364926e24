//! The slice method's volume stage against its build (issue 16), on `paper:R=4` in tight mode,
//! eps = 0.30 r, one thread, for `volume_refine` 0, 1 and 2. "build" is preparation and
//! `build_solution`; "volume" is what `cagebench solve` times as its volume stage: the bounds
//! of every probe's bounded component on a freshly built solution (so the buried-obstacle
//! reduction, computed once per solution, is included).
//!
//! After the criterion groups, the bench alternates one build and one volume stage for
//! `RATIO_PAIRS` pairs per level and prints the medians, their ratio, and the worst
//! `volume_upper / volume_lower` of the components: on a machine whose speed drifts, this
//! ratio is steadier than one taken from two groups measured seconds apart.
//! Run: `cargo bench --bench volume`.

use cagebench::method::{Location, Solution};
use cagebench::scene::Scene;
use cagebench::slice::{SlicePrepared, SliceSolution};
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use std::collections::{BTreeMap, BTreeSet};
use std::hint::black_box;
use std::time::Instant;

/// Alternated (build, volume) pairs of the ratio measurement, per level.
const RATIO_PAIRS: usize = 11;

fn given(refine: u32) -> BTreeMap<String, String> {
    [
        ("mode", "tight".to_string()),
        ("eps_frac", "0.30".to_string()),
        ("volume_refine", refine.to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect()
}

fn build(scene: &Scene, given: &BTreeMap<String, String>) -> SliceSolution {
    SlicePrepared::new(scene, given)
        .expect("prepare")
        .build_solution(1)
        .expect("build")
}

/// The volume stage: bounds of the probes' bounded components; the worst upper/lower ratio.
fn volumes(scene: &Scene, sol: &SliceSolution) -> f64 {
    let ids: BTreeSet<usize> = scene
        .probes
        .iter()
        .filter_map(|p| match sol.locate(&p.pose) {
            Location::Component(c) => Some(c),
            Location::Collision => None,
        })
        .filter(|&c| sol.component(c).bounded)
        .collect();
    ids.into_iter()
        .filter_map(|c| sol.volume_bounds(c))
        .map(|v| v.upper / v.lower)
        .fold(0.0, f64::max)
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn bench(c: &mut Criterion) {
    let scene = cagebench::families::load_scene("paper:R=4").expect("paper:R=4 loads");
    let mut g = c.benchmark_group("volume/paper:R=4/tight/eps0.30/1thread");
    g.sample_size(10);
    g.bench_function("build", |b| b.iter(|| black_box(build(&scene, &given(0)))));
    for refine in 0..=2 {
        let gv = given(refine);
        g.bench_function(format!("volume_refine={refine}"), |b| {
            b.iter_batched(
                || build(&scene, &gv),
                |sol| black_box(volumes(&scene, &sol)),
                BatchSize::LargeInput,
            )
        });
    }
    g.finish();

    for refine in 0..=2 {
        let gv = given(refine);
        let (mut tb, mut tv) = (Vec::new(), Vec::new());
        let mut ratio = 0.0;
        for _ in 0..RATIO_PAIRS {
            let t = Instant::now();
            let sol = build(&scene, &gv);
            tb.push(t.elapsed().as_secs_f64() * 1e3);
            let t = Instant::now();
            ratio = black_box(volumes(&scene, &sol));
            tv.push(t.elapsed().as_secs_f64() * 1e3);
        }
        let (mb, mv) = (median(&mut tb), median(&mut tv));
        eprintln!(
            "paper:R=4 tight eps 0.30, volume_refine {refine}: alternated {RATIO_PAIRS} pairs: \
             build median {mb:.2} ms, volume median {mv:.2} ms, volume / build {:.2}, \
             worst upper / lower {ratio:.4}",
            mv / mb
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
