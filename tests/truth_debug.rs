use cagebench::families::build_family;
use cagebench::truth::{find_path, Geometry, WitnessOptions, WitnessPlanner};
#[test]
#[ignore]
fn debug_maze() {
    let s = build_family("maze").unwrap();
    let pl = WitnessPlanner::new(&s, Geometry::Polygons);
    for p in &s.probes { println!("{} {:?} clr {}", p.name, p.pose, pl.clearance(&p.pose)); }
    println!("bounds {:?} diam {} r {}", s.bounds, s.object.diam(), s.object.min_radius());
    let a = s.probe("rooms-2-0-a").unwrap().pose;
    let b = s.probe("rooms-2-0-b").unwrap().pose;
    for seed in 0..3 {
        let w = find_path(&s, &a, &b, Geometry::Polygons, &WitnessOptions::default().with_seed(seed).with_max_time(20.0).with_max_iterations(200000));
        println!("seed {seed}: found {} it {} ms {:.0} {:?}", w.found, w.iterations, w.time_ms, w.failure);
    }
}
