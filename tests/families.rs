use cagebench::cover::{inner_cover, CoverParameters};
use cagebench::geometry::Polygon;
#[test]
fn dbg() {
    for (p, r) in [(Polygon::rect(190.0, -32.0, 222.0, 23.5), 15.0), (Polygon::rect(0.0, 0.0, 30.5, 100.0), 15.0),(Polygon::rect(0.0, 0.0, 100.0, 30.5), 15.0),(Polygon::rect(0.0, 0.0, 32.0, 100.0), 15.0), (Polygon::rect(115.0, -16.0, 140.0, 23.5), 10.0), (Polygon::rect(115.0, -16.0, 142.0, 23.5), 10.0)] {
        let c = inner_cover(&p, &CoverParameters::new(r));
        println!("{:?} R={} -> {} {:?}", p.bounds(), r, c.disc_count(), c.discs.iter().map(|d| (d.x, d.y)).collect::<Vec<_>>());
    }
}
