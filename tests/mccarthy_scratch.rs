use cagebench::baselines::mccarthy::McCarthyPrepared;
use cagebench::collision::BallModel;
use cagebench::geometry::Pose;
use cagebench::method::{Location, Solution};
use std::collections::BTreeMap;

#[test]
fn scratch() {
    let scene = cagebench::families::load_scene("paper:R=4").unwrap();
    let mut g = BTreeMap::new();
    g.insert("samples".to_string(), std::env::var("N").unwrap_or("100000".into()));
    let sol = McCarthyPrepared::new(&scene, &g).unwrap().build_solution(4).unwrap();
    let ball = BallModel::new(&scene);
    for th in [0.0, 1.5707] {
        let mut line = String::new();
        for i in 0..=65 {
            let x = -55.0 + i as f64;
            let p = Pose::new(x, 25.0, th);
            let sd = ball.signed_distance(&p);
            let l = sol.locate(&p);
            line += &match l { Location::Collision => format!("C{:.0} ", -sd), Location::Component(c) => format!("[{c}]{:.0} ", sd) };
        }
        println!("theta {th}: {line}");
    }
}
