//! `maze`: a seeded random maze of `size x size` square rooms and doors; some doors are too
//! narrow for the object. `size` scales the obstacle disc count from a few hundred
//! (`size = 1`) to about 10^5 (`size = 40` with the default `R`: 92 040 discs).
//!
//! Construction (all choices from `ChaCha8Rng::seed_from_u64(seed)`): a spanning tree of the
//! room grid by randomised Kruskal gets a door on each of its edges; every other interior
//! wall gets a door with probability `loops`; each door is narrow with probability
//! `narrow`; `exits` wide doors open the outer wall of distinct boundary rooms. Doors sit at
//! the middle of their wall.
//!
//! The object is the 5-disc bar of radius-`r` discs (thickness `t = 2.04 r`, radius
//! `4.15 r`). Rooms are `10 r` squares, walls `w = max(2.5 r, 4.2 R)` thick (so that the cover's interior
//! grid, spacing `1.73 R`, fits in every wall), wide doors
//! `t + r`, narrow doors `t / 2`.
//!
//! **Designed truth (polygons), from the maze graph.** Rooms joined by a wide door are
//! connected: the bar turns about a room's centre (clearance `0.85 r`), aligns with the door
//! and slides along the axis through the door's centre (clearance `r / 2`) to the next
//! room's centre; through an exit it slides out to infinity. A narrow door blocks: the bar's
//! inscribed disc (diameter `t <= w`) would have to cross the wall's mid-line inside a gap of
//! width `t / 2`. Regions are the components of the wide-door graph; a component with an
//! exit is unbounded. Only the first `probe_regions` components (in room order), any
//! unbounded one, and the `outside` are listed and probed (two probes each), so that large
//! mazes keep a small probe set; unlisted components are simply not described.
//!
//! **Designed widths** (ball model; [`super::widths`]): every path between rooms crosses a
//! door, and the wide doors are all alike: the bar slides through one along its axis keeping
//! `(t + r) / 2 - r = 0.52 r` plus the cover's inset of the door faces' discs (measured on
//! the scene's discs, for every wide door; no path keeps more through any of them), while a
//! narrow door (`t / 2 < 2 r`) blocks even the ball model (checked on the discs). The bar
//! turns about a room's centre with about `r`. So a region's two probes in different rooms
//! (`NAME-a` - `NAME-b`), and an unbounded region's probes and the way out (`NAME` -
//! `infinity`, `NAME` - `outside`) have the door's width. Polygons: `r / 2`. Stated only when
//! every wide door agrees, every narrow door blocks, and every probe involved keeps more than
//! the width (the outside probes move straight away from the maze, their clearance growing).

use super::shapes::{assemble, probe, region, Bar, Parts};
use super::widths::{straight_passage, StraightPassage, AGREE};
use super::{Family, FamilyParam, FamilyParams};
use crate::collision::BallModel;
use crate::error::Result;
use crate::geometry::{Disc, Polygon, P2, V2};
use crate::scene::{DesignedWidth, Scene};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;
use std::f64::consts::{FRAC_PI_2, TAU};

const MAX_SIZE: usize = 64;

pub struct Maze;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Door {
    None,
    Wide,
    Narrow,
}

fn find(p: &mut [usize], mut x: usize) -> usize {
    while p[x] != x {
        p[x] = p[p[x]];
        x = p[x];
    }
    x
}

/// Rectangles of a wall along one axis from `lo` to `hi`, cut by door intervals.
fn cut(lo: f64, hi: f64, mut doors: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    doors.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = Vec::new();
    let mut start = lo;
    for (a, b) in doors {
        if a > start {
            out.push((start, a));
        }
        start = start.max(b);
    }
    if hi > start {
        out.push((start, hi));
    }
    out
}

impl Family for Maze {
    fn name(&self) -> &'static str {
        "maze"
    }

    fn description(&self) -> &'static str {
        "a seeded random maze of size x size rooms, wide and narrow doors, optional exits; \
         truth from the wide-door graph; size scales the disc count (size 40: about 1e5)"
    }

    fn parameters(&self) -> Vec<FamilyParam> {
        let p = |key, default: &str, doc| FamilyParam {
            key,
            default: default.to_string(),
            doc,
        };
        vec![
            p("size", "4", "rooms per side (1 to 64)"),
            p("seed", "0", "seed of the maze"),
            p(
                "narrow",
                "0.3",
                "probability that a door is too narrow for the object",
            ),
            p(
                "loops",
                "0.1",
                "probability of a door in a wall off the spanning tree",
            ),
            p(
                "exits",
                "1",
                "wide doors in the outer wall (0 to 8, at most 4 size)",
            ),
            p("r", "1", "object disc radius"),
            p(
                "R",
                "0.6",
                "obstacle cover disc radius (walls are max(2.5 r, 4.2 R) thick)",
            ),
            p(
                "probe_regions",
                "12",
                "how many components (in room order) get probes",
            ),
        ]
    }

    fn build(&self, params: &FamilyParams) -> Result<Scene> {
        let n = params.usize("size")?;
        let seed = params.u64("seed")?;
        let p_narrow = params.f64("narrow")?;
        let p_loops = params.f64("loops")?;
        let exits = params.usize("exits")?;
        let r = params.positive("r")?;
        let big_r = params.positive("R")?;
        let probe_regions = params.usize("probe_regions")?;
        if n == 0 || n > MAX_SIZE {
            return Err(params.reject("size", format!("must be between 1 and {MAX_SIZE}")));
        }
        for (key, v) in [("narrow", p_narrow), ("loops", p_loops)] {
            if !(0.0..=1.0).contains(&v) {
                return Err(params.reject(key, "must be a probability in [0, 1]"));
            }
        }
        if exits > 8 || exits > 4 * n {
            return Err(params.reject(
                "exits",
                format!("must be at most min(8, 4 size) = {}", (4 * n).min(8)),
            ));
        }
        if probe_regions == 0 || probe_regions > 1000 {
            return Err(params.reject("probe_regions", "must be between 1 and 1000"));
        }
        let bar = Bar::by_discs(5, r, 1.5 * r);
        let t = bar.thickness();
        let room = 10.0 * r;
        let w = (2.5 * r).max(4.2 * big_r);
        let c = room + w;
        let (wide, narrow) = (t + r, 0.5 * t);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let idx = |i: usize, j: usize| j * n + i;
        // Interior walls: (room a, room b, vertical?) with a left of / below b.
        let mut edges: Vec<(usize, usize, bool)> = Vec::new();
        for j in 0..n {
            for i in 0..n {
                if i + 1 < n {
                    edges.push((idx(i, j), idx(i + 1, j), true));
                }
                if j + 1 < n {
                    edges.push((idx(i, j), idx(i, j + 1), false));
                }
            }
        }
        edges.shuffle(&mut rng);
        let mut tree: Vec<usize> = (0..n * n).collect();
        let mut doors: Vec<Door> = Vec::with_capacity(edges.len());
        for &(a, b, _) in &edges {
            let (ra, rb) = (find(&mut tree, a), find(&mut tree, b));
            let open = if ra != rb {
                tree[ra] = rb;
                true
            } else {
                rng.random::<f64>() < p_loops
            };
            doors.push(if !open {
                Door::None
            } else if rng.random::<f64>() < p_narrow {
                Door::Narrow
            } else {
                Door::Wide
            });
        }
        // Exits: distinct boundary sides (room, side 0..4 = bottom, right, top, left).
        let mut sides: Vec<(usize, usize, u8)> = Vec::new();
        for k in 0..n {
            sides.push((k, 0, 0));
            sides.push((n - 1, k, 1));
            sides.push((k, n - 1, 2));
            sides.push((0, k, 3));
        }
        sides.shuffle(&mut rng);
        sides.truncate(exits);
        // Components of the wide-door graph.
        let mut comp: Vec<usize> = (0..n * n).collect();
        for (e, &(a, b, _)) in edges.iter().enumerate() {
            if doors[e] == Door::Wide {
                let (ra, rb) = (find(&mut comp, a), find(&mut comp, b));
                comp[ra] = rb;
            }
        }
        // Door intervals per wall line.
        let centre = |k: usize| (k as f64 + 0.5) * c + 0.5 * w;
        // Every door as (passage, wide?), for the designed widths.
        let mut passages: Vec<(StraightPassage, bool)> = Vec::new();
        let door_passage = |cx: f64, cy: f64, vertical_wall: bool, width: f64| StraightPassage {
            centre: P2::new(cx, cy),
            axis: if vertical_wall {
                V2::new(1.0, 0.0)
            } else {
                V2::new(0.0, 1.0)
            },
            half_width: 0.5 * width,
            half_length: 0.5 * w,
        };
        let mut hdoors: BTreeMap<usize, Vec<(f64, f64)>> = BTreeMap::new(); // row line j
        let mut vdoors: BTreeMap<(usize, usize), f64> = BTreeMap::new(); // (line i, row j)
        for (e, &(a, _, vertical)) in edges.iter().enumerate() {
            let width = match doors[e] {
                Door::None => continue,
                Door::Wide => wide,
                Door::Narrow => narrow,
            };
            let (ia, ja) = (a % n, a / n);
            let is_wide = doors[e] == Door::Wide;
            if vertical {
                let x0 = (ia + 1) as f64 * c;
                passages.push((door_passage(x0 + 0.5 * w, centre(ja), true, width), is_wide));
                vdoors.insert((ia + 1, ja), width);
            } else {
                let y0 = (ja + 1) as f64 * c;
                passages.push((
                    door_passage(centre(ia), y0 + 0.5 * w, false, width),
                    is_wide,
                ));
                let x = centre(ia);
                hdoors
                    .entry(ja + 1)
                    .or_default()
                    .push((x - 0.5 * width, x + 0.5 * width));
            }
        }
        let mut unbounded = vec![false; n * n];
        for &(i, j, side) in &sides {
            let (line, along) = match side {
                0 => (0, i),
                2 => (n, i),
                1 => (n, j),
                _ => (0, j),
            };
            let at = line as f64 * c + 0.5 * w;
            passages.push(if side % 2 == 0 {
                (door_passage(centre(along), at, false, wide), true)
            } else {
                (door_passage(at, centre(along), true, wide), true)
            });
            match side {
                0 => hdoors
                    .entry(0)
                    .or_default()
                    .push((centre(i) - 0.5 * wide, centre(i) + 0.5 * wide)),
                2 => hdoors
                    .entry(n)
                    .or_default()
                    .push((centre(i) - 0.5 * wide, centre(i) + 0.5 * wide)),
                1 => {
                    vdoors.insert((n, j), wide);
                }
                _ => {
                    vdoors.insert((0, j), wide);
                }
            }
            let root = find(&mut comp, idx(i, j));
            unbounded[root] = true;
        }
        let total = n as f64 * c + w;
        let mut polygons = Vec::new();
        for j in 0..=n {
            let y0 = j as f64 * c;
            for (x0, x1) in cut(0.0, total, hdoors.remove(&j).unwrap_or_default()) {
                polygons.push(Polygon::rect(x0, y0, x1, y0 + w));
            }
        }
        for i in 0..=n {
            let x0 = i as f64 * c;
            for j in 0..n {
                let (lo, hi) = (j as f64 * c + 0.5 * w, (j + 1) as f64 * c + 0.5 * w);
                let door = vdoors
                    .get(&(i, j))
                    .map(|&width| vec![(centre(j) - 0.5 * width, centre(j) + 0.5 * width)])
                    .unwrap_or_default();
                for (y0, y1) in cut(lo, hi, door) {
                    polygons.push(Polygon::rect(x0, y0, x0 + w, y1));
                }
            }
        }
        // Regions and probes.
        let mut members: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
        for room_id in 0..n * n {
            let root = find(&mut comp, room_id);
            members.entry(root).or_default().push(room_id);
        }
        let mut groups: Vec<(bool, Vec<usize>)> = members
            .into_iter()
            .map(|(root, rooms)| (unbounded[root], rooms))
            .collect();
        groups.sort_by_key(|g| g.1[0]);
        let mut chosen: Vec<usize> = (0..groups.len().min(probe_regions)).collect();
        if let Some(k) = groups.iter().position(|g| g.0) {
            if !chosen.contains(&k) {
                chosen.push(k);
            }
        }
        let mut regions = vec![region("outside", false)];
        let mut probes = Vec::new();
        let d = 0.3 * r;
        for &k in &chosen {
            let (open, rooms) = &groups[k];
            let first = rooms[0];
            let name = format!("rooms-{}-{}", first % n, first / n);
            regions.push(region(&name, !open));
            let last = *rooms.last().unwrap_or(&first);
            let (a0, a1): (f64, f64) = (rng.random::<f64>() * TAU, rng.random::<f64>() * TAU);
            let (fx, fy) = (centre(first % n), centre(first / n));
            probes.push(probe(format!("{name}-a"), fx, fy, a0, Some(&name)));
            if last != first {
                let (lx, ly) = (centre(last % n), centre(last / n));
                probes.push(probe(format!("{name}-b"), lx, ly, a1, Some(&name)));
            } else {
                probes.push(probe(format!("{name}-b"), fx + d, fy - d, a1, Some(&name)));
            }
        }
        probes.push(probe(
            "out-a",
            0.5 * total,
            -w - 6.0 * r,
            0.0,
            Some("outside"),
        ));
        probes.push(probe(
            "out-b",
            -6.0 * r,
            0.5 * total,
            FRAC_PI_2,
            Some("outside"),
        ));
        let mut scene = assemble(
            self.name(),
            params,
            Parts {
                polygons,
                explicit: Vec::new(),
                big_r,
                bar,
                probes,
                regions,
                connected: Vec::new(),
                bounds_margin: 10.0 * r,
            },
            0.01 * r,
        )?;
        if let Some(width) = door_width(&scene, &passages, c, r) {
            scene.designed_widths = maze_widths(&scene, width, r, c);
        }
        Ok(scene)
    }
}

/// The wide doors' common ball-model width, when every wide door agrees and every narrow
/// door blocks the ball model (see the module doc).
fn door_width(
    scene: &Scene,
    passages: &[(StraightPassage, bool)],
    pitch: f64,
    r: f64,
) -> Option<f64> {
    // Obstacle discs bucketed by room pitch, so that each door looks at its neighbourhood.
    let key = |p: &P2| ((p.x / pitch).floor() as i64, (p.y / pitch).floor() as i64);
    let mut grid: BTreeMap<(i64, i64), Vec<Disc>> = BTreeMap::new();
    for d in &scene.obstacles.discs {
        grid.entry(key(&d.center())).or_default().push(*d);
    }
    let (mut lower, mut upper) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut half = 0.0f64;
    for (p, wide) in passages {
        let (kx, ky) = key(&p.centre);
        let near: Vec<Disc> = (kx - 1..=kx + 1)
            .flat_map(|i| (ky - 1..=ky + 1).map(move |j| (i, j)))
            .filter_map(|k| grid.get(&k))
            .flatten()
            .copied()
            .collect();
        let w = straight_passage(&near, p, r)?;
        if *wide {
            lower = lower.min(w.lower);
            upper = upper.max(w.upper);
            half = half.max(p.half_width);
        } else if w.upper >= 0.0 {
            return None;
        }
    }
    let ok = lower.is_finite() && lower > 0.0 && upper - lower <= AGREE * half;
    ok.then_some(lower)
}

/// The designed widths of a maze whose wide doors are `width` wide (ball model).
fn maze_widths(scene: &Scene, width: f64, r: f64, pitch: f64) -> Vec<DesignedWidth> {
    let ball = BallModel::new(scene);
    let keeps = |name: &str| {
        scene
            .probe(name)
            .is_some_and(|p| ball.signed_distance(&p.pose) > width)
    };
    let outside_keeps = scene
        .probes
        .iter()
        .filter(|p| p.region.as_deref() == Some("outside"))
        .all(|p| ball.signed_distance(&p.pose) > width);
    let derivation = format!(
        "bar along a wide door's axis: (t + r)/2 - r = {} plus the door faces' cover inset \
         (measured on every wide door's discs); every path between rooms crosses a door, \
         narrow doors block; polygons r/2",
        0.52 * r
    );
    let dw = |a: &str, b: &str| DesignedWidth {
        a: a.to_string(),
        b: b.to_string(),
        width,
        polygon_width: Some(0.5 * r),
        derivation: derivation.clone(),
    };
    let mut out = Vec::new();
    for reg in &scene.truth.regions {
        if reg.name == "outside" {
            continue;
        }
        let (a, b) = (format!("{}-a", reg.name), format!("{}-b", reg.name));
        let (pa, pb) = (scene.probe(&a), scene.probe(&b));
        let (Some(pa), Some(pb)) = (pa, pb) else {
            continue;
        };
        if !(keeps(&a) && keeps(&b)) {
            continue;
        }
        // Different rooms: their centres are a room pitch apart, a room's probes 0.42 r.
        let far = (pa.pose.x - pb.pose.x).hypot(pa.pose.y - pb.pose.y);
        if far > 0.5 * pitch {
            out.push(dw(&a, &b));
        }
        if !reg.bounded && outside_keeps {
            out.push(dw(&reg.name, "infinity"));
            out.push(dw(&reg.name, "outside"));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use crate::families::build_family;
    use crate::geometry::Pose;
    use crate::truth::planner::WitnessPlanner;
    use crate::truth::Geometry;

    #[test]
    fn maze_states_the_wide_door_width() {
        let s = build_family("maze:size=4,seed=0").unwrap();
        assert!(!s.designed_widths.is_empty(), "{:?}", s.truth);
        for w in &s.designed_widths {
            // (t + r)/2 - r = 0.52 r plus an inset of about 1e-6 R.
            assert!(w.width > 0.52 && w.width < 0.52 + 1e-5, "{w:?}");
            assert_eq!(w.polygon_width, Some(0.5));
        }
        // A probe pair in different rooms, or an unbounded region's way out, is listed.
        let planner = WitnessPlanner::new(&s, Geometry::Ball);
        for w in &s.designed_widths {
            for name in [&w.a, &w.b] {
                if let Some(p) = s.probe(name) {
                    assert!(planner.clearance(&p.pose) > w.width, "{name}");
                }
            }
        }
        // The bar along a wide door's axis, sliding through it: its smallest clearance (where
        // its middle disc passes a face disc) is the width. Doors sit at the middle of walls;
        // vertical wall line i, row j: door centre (i c + w/2, (j + 0.5) c + w/2).
        let (c, wall) = (10.0 + 2.52, 2.52);
        let width = s.designed_widths[0].width;
        let mut found = false;
        for i in 1..4 {
            for j in 0..4 {
                let (x, y) = (i as f64 * c + 0.5 * wall, (j as f64 + 0.5) * c + 0.5 * wall);
                let worst = (0..=2520)
                    .map(|k| planner.clearance(&Pose::new(x - 1.26 + 1e-3 * k as f64, y, 0.0)))
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    worst < 0.0 || worst >= width - 1e-12,
                    "door at {x}, {y}: {worst}"
                );
                if (worst - width).abs() < 1e-6 {
                    found = true;
                }
            }
        }
        assert!(found, "no wide vertical door with the stated clearance");
    }
}
