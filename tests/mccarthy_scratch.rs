use cagebench::baselines::mccarthy::McCarthyPrepared;
use cagebench::geometry::{Bounds, Disc, Pose};
use cagebench::method::{Location, Solution};
use cagebench::scene::*;
use std::collections::BTreeMap;
use std::f64::consts::TAU;

fn ring(n: usize, ring: f64) -> Scene {
    let discs: Vec<Disc> = (0..n).map(|k| { let a = TAU * k as f64 / n as f64; Disc::new(ring * a.cos(), ring * a.sin(), 1.0) }).collect();
    let object = Object::from_input(vec![Disc::new(-2.0, 0.0, 1.0), Disc::new(0.0, 0.0, 1.0), Disc::new(2.0, 0.0, 1.0)], None, None, ReferencePoint::Enclosing);
    let e = ring + 2.0;
    Scene { name: "ring".into(), source: SceneSource::File { path: "code".into() }, bounds: Bounds::new(-e, -e, e, e),
        obstacles: Obstacles::new(vec![], discs, 1.0), object, cover: CoverSettings { obstacle_radius: 1.0, object_radius: 1.0 },
        probes: vec![], truth: DesignedTruth::default(), warnings: vec![] }
}

#[test]
fn scratch() {
    let scene = ring(60, 6.0);
    for n in ["20000", "50000", "100000"] {
    let mut g = BTreeMap::new();
    g.insert("samples".to_string(), n.to_string());
    let sol = McCarthyPrepared::new(&scene, &g).unwrap().build_solution(4).unwrap();
    let locs: Vec<_> = [0.0, 0.01, 1.0, 3.0, TAU - 0.01].iter().map(|&t| sol.locate(&Pose::new(0.0, 0.0, t))).collect();
    for th in [0.0, 1.5707, 0.7] {
        let mut line = String::new();
        for i in 0..=40 {
            let x = i as f64 * 0.25;
            let l = sol.locate(&Pose::new(x, 0.0, th));
            let lc = sol.complex().locate(&sol.lift(&Pose::new(x, 0.0, th)));
            line += &match (l, lc) { (Location::Collision, cagebench::baselines::mccarthy::complex::LiftedLocation::Covered) => "X ".to_string(), (Location::Collision, cagebench::baselines::mccarthy::complex::LiftedLocation::Component(c)) => format!("c{c} "), (Location::Component(c), _) => format!("{c} ") };
        }
        println!("theta {th}: {line}");
    }
    let out = sol.locate(&Pose::new(8.0, 0.0, 0.0));
    println!("{n}: {locs:?} out {out:?} {:?} {}", locs.iter().map(|l| match l { Location::Component(c) => sol.component(*c).bounded, _ => false }).collect::<Vec<_>>(), sol.stats());
    }
}
