//! `discfield`: a seeded field of obstacle discs of unequal radii, with probes whose truth is
//! known by construction (issue 14), of the kind motion-planning test suites ship. Everything
//! is discs: the explicit obstacle discs are the real geometry.
//!
//! **Object** (`object`). `bar`: three discs of radius `r` on a line, centres `spacing`
//! apart, G at the middle disc's centre (the centre of the circle enclosing the three
//! centres); `disc`: the middle disc alone. Its radius about G is `rho_obj = spacing + r`
//! (bar) or `r` (disc).
//!
//! **Rooms** (`rooms`). Room k (1-based) has a centre `C_k` and a ring of obstacle discs
//! `(X_i, R_i)`, `i = 0 .. n - 1`, their centres on the circle of radius `a = room_radius`
//! about `C_k` at increasing angles (a random phase first), radii uniform in
//! `[R_min, R_max]`. The free gap between consecutive discs along their line of centres,
//! `g_i = |X_i - X_{i+1}| - R_i - R_{i+1}` (indices mod n: the last gap closes the ring), is
//! `g_i = s u_i G` with `G = 2 r gap_max`, `u_i` uniform in `[0, 1]` and one factor `s` in
//! `[0, 1]` per ring, solved by bisection so that the angular steps
//! `2 asin((R_i + R_{i+1} + g_i) / 2 a)` add up to one turn; `n` is the smallest count for
//! which such an `s` exists, and a draw that closes for no `n` is drawn again (the family
//! fails, naming `gap_max`, after [`RING_DRAWS`] draws). The closing step is whatever is left
//! of the turn, never more than its target, so every gap, the closing one included, is at
//! most `G` (and at least 0 up to rounding). Room centres are uniform in
//! `[F, size - F]^2`, `F = a + R_max`, redrawn until every two are `2 F + 2 r` apart: rings
//! neither overlap nor nest.
//!
//! **Clutter** (`clutter`). Discs with centres uniform in `[0, size]^2` and radii in
//! `[R_min, R_max]`, redrawn until each lies outside every ring's outer circle (radius
//! `a + R_max`) by at least `r`: never inside a room, never on a ring. They may overlap each
//! other; they make the outside irregular and carry no designed truth.
//!
//! **Probes.** Room k: `room-k-a` at `C_k`, theta 0, and `room-k-b` at `C_k + (0.6 r, 0)`,
//! theta 1.2, region `room-k` (bounded). Outside: `out-a` and `out-b`, `rho_obj + 2` beyond
//! the obstacles' bounding box (to its right and below it), region `outside` (unbounded).
//!
//! **Designed truth (the discs).**
//! - *The rings are walls for the middle disc.* Consecutive ring discs a, b satisfy
//!   `|X_a - X_b| = R_a + R_b + g_ab < R_a + R_b + 2 r`, since `g_ab <= G = 2 r gap_max` and
//!   `gap_max <= 0.99`; the code checks every pair with the margin `1e-6 r`
//!   ([`GAP_MARGIN_FRAC`]). A point of the segment `[X_a, X_b]` at distance `t` from `X_a`
//!   then has `t < R_a + r` or `|X_a - X_b| - t < R_b + r`: the segment lies in the union of
//!   the open discs `D(X_a, R_a + r)` and `D(X_b, R_b + r)`, where the middle disc's centre
//!   collides. So the closed polygon `P_k` through the ring's centres lies in the middle
//!   disc's collision set. `P_k` is convex: inscribed in the circle, vertices at increasing
//!   angles making one turn (the code checks that `C_k` lies strictly left of every edge and
//!   that the steps add up to one turn).
//! - *Every room is a cage, apart from everything else.* The middle disc is centred at G for
//!   both objects, whatever theta, and it is part of both. A path from a pose with G inside
//!   `P_k` to one with G outside moves G continuously across the boundary of `P_k`, where the
//!   object collides. The room's probes lie strictly inside `P_k` (checked, every edge); every
//!   other probe lies outside the circle of radius `a` about `C_k` (checked), so outside
//!   `P_k`; an escape ends outside it too. Region `room-k` is bounded and disconnected from
//!   every other room and from the outside; a free path of the bar would be one of its
//!   middle disc, so this holds for the bar as for the disc.
//! - *The two probes of a room are connected.* The parameters must give
//!   `a - R_max >= rho_obj + 0.6 r + m` with the turning margin `m = r`
//!   ([`TURN_MARGIN_FRAC`]; else an error naming `room_radius`), and the code checks that
//!   every obstacle disc keeps `|X - C_k| - R > rho_obj + 0.6 r + m / 2`. A pose with G
//!   within `0.6 r` of `C_k` is then free with clearance above `m / 2`: the object turns at
//!   `C_k` from theta 0 to 1.2 and slides by `0.6 r` to `room-k-b`.
//! - *The outside probes escape*: they lie beyond the obstacles' bounding box grown by
//!   `rho_obj`, and move away freely. Both are in the unbounded class.
//!
//! Unlike `ring` or `corridor` there is no ambiguous band: the parameters' ranges keep every
//! claim away from its boundary case (`gap_max <= 0.99`, the turning margin), and the code
//! checks the margins on the generated discs themselves.
//!
//! What it exercises: many unequal radii (the slice method's unweighted Delaunay loses
//! tightness on them, METHOD.md section 2), walls made of separate discs with gaps up to
//! almost the object's width, and several cages at once.

use super::{Family, FamilyParam, FamilyParams};
use crate::error::{Error, Result};
use crate::geometry::{Disc, Pose, P2};
use crate::scene::{
    CoverSettings, DesignedTruth, Object, Obstacles, Probe, ReferencePoint, Region, Scene,
    SceneSource,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;

/// Largest accepted `gap_max`: ring gaps stay at least `2 r (1 - GAP_MAX_LIMIT)` narrower
/// than the middle disc.
const GAP_MAX_LIMIT: f64 = 0.99;
/// Every consecutive ring pair must satisfy `|X_a - X_b| < R_a + R_b + 2 r - GAP_MARGIN_FRAC r`.
const GAP_MARGIN_FRAC: f64 = 1e-6;
/// Clear radius of a room beyond the object's turning circle and the probe offset, in units
/// of `r`: `room_radius - R_max >= rho_obj + PROBE_OFFSET_FRAC r + TURN_MARGIN_FRAC r`.
const TURN_MARGIN_FRAC: f64 = 1.0;
/// Offset of the second room probe from the room centre, in units of `r`.
const PROBE_OFFSET_FRAC: f64 = 0.6;
/// Clutter keeps this many `r` outside every ring's outer circle.
const CLUTTER_MARGIN_FRAC: f64 = 1.0;
/// Rings' outer circles stay this many `r` apart.
const ROOM_SEPARATION_FRAC: f64 = 2.0;
/// Distance of the outside probes beyond the obstacles' bounding box grown by `rho_obj`.
const OUTSIDE_DISTANCE: f64 = 2.0;
/// Ring draws before the family gives up on closing a ring.
const RING_DRAWS: usize = 1000;
/// Draws per room centre and per clutter disc before the family gives up placing it.
const PLACEMENT_DRAWS: usize = 10_000;
const MAX_ROOMS: usize = 64;
const MAX_CLUTTER: usize = 100_000;
const MAX_RING_DISCS: usize = 10_000;
const MAX_SIZE: f64 = 1e6;

pub struct Discfield;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum ObjectKind {
    Bar,
    Disc,
}

/// The validated parameters of one scene.
struct Layout {
    seed: u64,
    object: ObjectKind,
    rooms: usize,
    clutter: usize,
    size: f64,
    r: f64,
    spacing: f64,
    r_min: f64,
    r_max: f64,
    gap_max: f64,
    room_radius: f64,
}

/// The generated discs: room centres, their rings (in angular order) and the clutter.
struct Field {
    centres: Vec<P2>,
    rings: Vec<Vec<Disc>>,
    clutter: Vec<Disc>,
}

fn uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.random::<f64>()
}

fn dist(a: &P2, b: &P2) -> f64 {
    (a - b).norm()
}

impl Layout {
    fn from_params(params: &FamilyParams) -> Result<Layout> {
        let seed = params.u64("seed")?;
        let object = match params.string("object")?.as_str() {
            "bar" => ObjectKind::Bar,
            "disc" => ObjectKind::Disc,
            _ => return Err(params.reject("object", "expected `bar` or `disc`")),
        };
        let rooms = params.usize("rooms")?;
        let clutter = params.usize("clutter")?;
        let size = params.positive("size")?;
        let r = params.positive("r")?;
        let spacing = params.positive("spacing")?;
        let r_min = params.positive("R_min")?;
        let r_max = params.positive("R_max")?;
        let gap_max = params.f64("gap_max")?;
        let room_radius = params.positive("room_radius")?;
        if rooms > MAX_ROOMS {
            return Err(params.reject("rooms", format!("must be at most {MAX_ROOMS}")));
        }
        if clutter > MAX_CLUTTER {
            return Err(params.reject("clutter", format!("must be at most {MAX_CLUTTER}")));
        }
        if rooms == 0 && clutter == 0 {
            return Err(params.reject(
                "clutter",
                "must be at least 1 when rooms = 0 (a scene needs an obstacle)",
            ));
        }
        if size > MAX_SIZE {
            return Err(params.reject("size", format!("must be at most {MAX_SIZE}")));
        }
        if r_max < r_min {
            return Err(params.reject("R_max", format!("must be at least R_min = {r_min}")));
        }
        if gap_max <= 0.0 || gap_max > GAP_MAX_LIMIT {
            return Err(params.reject(
                "gap_max",
                format!(
                    "must be in (0, {GAP_MAX_LIMIT}]: ring gaps must stay narrower than the \
                     middle disc's diameter 2 r"
                ),
            ));
        }
        let lay = Layout {
            seed,
            object,
            rooms,
            clutter,
            size,
            r,
            spacing,
            r_min,
            r_max,
            gap_max,
            room_radius,
        };
        let need = lay.rho_obj() + lay.probe_offset() + TURN_MARGIN_FRAC * r;
        if room_radius - r_max < need {
            return Err(params.reject(
                "room_radius",
                format!(
                    "room_radius - R_max must be at least {need} (the object's radius {} + the \
                     probe offset {} + the turning margin {}), so that the object turns inside",
                    lay.rho_obj(),
                    lay.probe_offset(),
                    TURN_MARGIN_FRAC * r
                ),
            ));
        }
        // Each angular step is at least 2 asin(R_min / a).
        let most = (TAU / (2.0 * (r_min / room_radius).min(1.0).asin())).ceil();
        if most > MAX_RING_DISCS as f64 {
            return Err(params.reject(
                "R_min",
                format!(
                    "rings of radius room_radius = {room_radius} could need {most} discs of \
                     radius R_min, more than {MAX_RING_DISCS}"
                ),
            ));
        }
        if rooms > 0 && size < 2.0 * lay.footprint() {
            return Err(params.reject(
                "size",
                format!(
                    "must be at least 2 (room_radius + R_max) = {} to hold a room",
                    2.0 * lay.footprint()
                ),
            ));
        }
        Ok(lay)
    }

    /// The object's radius about G.
    fn rho_obj(&self) -> f64 {
        match self.object {
            ObjectKind::Bar => self.spacing + self.r,
            ObjectKind::Disc => self.r,
        }
    }

    fn probe_offset(&self) -> f64 {
        PROBE_OFFSET_FRAC * self.r
    }

    /// Radius of a ring's outer circle.
    fn footprint(&self) -> f64 {
        self.room_radius + self.r_max
    }

    /// Largest free gap between consecutive ring discs.
    fn big_g(&self) -> f64 {
        2.0 * self.r * self.gap_max
    }

    fn object(&self) -> Object {
        let s = self.spacing;
        let discs = match self.object {
            ObjectKind::Bar => vec![
                Disc::new(-s, 0.0, self.r),
                Disc::new(0.0, 0.0, self.r),
                Disc::new(s, 0.0, self.r),
            ],
            ObjectKind::Disc => vec![Disc::new(0.0, 0.0, self.r)],
        };
        Object::from_input(discs, None, None, ReferencePoint::Enclosing)
    }

    fn generate(&self, params: &FamilyParams) -> Result<Field> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let centres = self.place_rooms(params, &mut rng)?;
        let rings = centres
            .iter()
            .map(|c| self.ring(params, c, &mut rng))
            .collect::<Result<Vec<_>>>()?;
        let clutter = self.clutter(params, &centres, &mut rng)?;
        Ok(Field {
            centres,
            rings,
            clutter,
        })
    }

    fn place_rooms(&self, params: &FamilyParams, rng: &mut ChaCha8Rng) -> Result<Vec<P2>> {
        let f = self.footprint();
        let apart = 2.0 * f + ROOM_SEPARATION_FRAC * self.r;
        let mut centres: Vec<P2> = Vec::with_capacity(self.rooms);
        for k in 0..self.rooms {
            let placed = (0..PLACEMENT_DRAWS).find_map(|_| {
                let c = P2::new(
                    uniform(rng, f, self.size - f),
                    uniform(rng, f, self.size - f),
                );
                centres.iter().all(|o| dist(o, &c) >= apart).then_some(c)
            });
            match placed {
                Some(c) => centres.push(c),
                None => {
                    return Err(params.reject(
                        "rooms",
                        format!(
                            "room {} found no place {apart} away from the others in a field of \
                             size {} after {PLACEMENT_DRAWS} draws: raise size or lower rooms",
                            k + 1,
                            self.size
                        ),
                    ))
                }
            }
        }
        Ok(centres)
    }

    /// Angular step between consecutive ring discs of radii `ra`, `rb` with free gap `g`.
    fn step(&self, ra: f64, rb: f64, g: f64) -> f64 {
        2.0 * ((ra + rb + g) / (2.0 * self.room_radius)).min(1.0).asin()
    }

    /// The ring of the room at `centre` (see the module documentation).
    fn ring(&self, params: &FamilyParams, centre: &P2, rng: &mut ChaCha8Rng) -> Result<Vec<Disc>> {
        let big_g = self.big_g();
        for _ in 0..RING_DRAWS {
            let phase = uniform(rng, 0.0, TAU);
            let mut radii = vec![uniform(rng, self.r_min, self.r_max)];
            let mut fracs = vec![rng.random::<f64>()];
            // Sums of the steps of the open chain 0 - 1 - ... - (n - 1) at s = 0 and s = 1.
            let (mut open0, mut open1) = (0.0, 0.0);
            while open0 <= TAU && radii.len() < MAX_RING_DISCS {
                let (ra, u) = (radii[radii.len() - 1], fracs[fracs.len() - 1]);
                let rb = uniform(rng, self.r_min, self.r_max);
                open0 += self.step(ra, rb, 0.0);
                open1 += self.step(ra, rb, u * big_g);
                radii.push(rb);
                fracs.push(rng.random::<f64>());
                let n = radii.len();
                if n < 3 {
                    continue;
                }
                let (last, ul) = (radii[n - 1], fracs[n - 1]);
                let close0 = open0 + self.step(last, radii[0], 0.0);
                let close1 = open1 + self.step(last, radii[0], ul * big_g);
                if close0 <= TAU && TAU <= close1 {
                    return Ok(self.close_ring(centre, phase, &radii, &fracs));
                }
            }
        }
        Err(params.reject(
            "gap_max",
            format!(
                "no ring of discs with radii in [R_min, R_max] and gaps in [0, 2 r gap_max] \
                 closed around room_radius = {} in {RING_DRAWS} draws: raise gap_max or widen \
                 [R_min, R_max]",
                self.room_radius
            ),
        ))
    }

    /// The ring of `radii.len()` discs whose steps at `s = 0` add up to at most one turn and
    /// at `s = 1` to at least one: bisects `s`, then places the discs; the closing step is
    /// what is left of the turn (at most its target at `s`).
    fn close_ring(&self, centre: &P2, phase: f64, radii: &[f64], fracs: &[f64]) -> Vec<Disc> {
        let n = radii.len();
        let big_g = self.big_g();
        let steps = |s: f64| -> f64 {
            (0..n)
                .map(|i| self.step(radii[i], radii[(i + 1) % n], s * fracs[i] * big_g))
                .sum()
        };
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if steps(mid) < TAU {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let mut angle = phase;
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            out.push(Disc::new(
                centre.x + self.room_radius * angle.cos(),
                centre.y + self.room_radius * angle.sin(),
                radii[i],
            ));
            angle += self.step(radii[i], radii[(i + 1) % n], hi * fracs[i] * big_g);
        }
        out
    }

    fn clutter(
        &self,
        params: &FamilyParams,
        centres: &[P2],
        rng: &mut ChaCha8Rng,
    ) -> Result<Vec<Disc>> {
        let keep_out = self.footprint() + CLUTTER_MARGIN_FRAC * self.r;
        let mut out = Vec::with_capacity(self.clutter);
        for k in 0..self.clutter {
            let placed = (0..PLACEMENT_DRAWS).find_map(|_| {
                let c = P2::new(uniform(rng, 0.0, self.size), uniform(rng, 0.0, self.size));
                let rad = uniform(rng, self.r_min, self.r_max);
                centres
                    .iter()
                    .all(|o| dist(o, &c) >= keep_out + rad)
                    .then_some(Disc::new(c.x, c.y, rad))
            });
            match placed {
                Some(d) => out.push(d),
                None => {
                    return Err(params.reject(
                        "size",
                        format!(
                            "clutter disc {} found no place outside the rooms after \
                             {PLACEMENT_DRAWS} draws: raise size",
                            k + 1
                        ),
                    ))
                }
            }
        }
        Ok(out)
    }
}

/// Checks the designed truth's premises on the generated discs (module documentation);
/// a failure is a family bug.
fn check_truth_premises(lay: &Layout, field: &Field, scene: &Scene) -> Result<()> {
    let bug = |what: String| Error::Other(format!("scene `{}`: family bug: {what}", scene.name));
    let r = lay.r;
    let g = &scene.object.discs;
    // The middle disc is centred at G.
    if !g.iter().any(|d| d.x.hypot(d.y) <= 1e-12 * r && d.r == r) {
        return Err(bug("no object disc of radius r centred at G".into()));
    }
    let clear = lay.rho_obj() + lay.probe_offset() + 0.5 * TURN_MARGIN_FRAC * r;
    for (k, (c, ring)) in field.centres.iter().zip(&field.rings).enumerate() {
        let room = format!("room-{}", k + 1);
        let n = ring.len();
        let mut turn = 0.0;
        for i in 0..n {
            let (a, b) = (&ring[i], &ring[(i + 1) % n]);
            let d = dist(&a.center(), &b.center());
            if d.is_nan() || d >= a.r + b.r + 2.0 * r - GAP_MARGIN_FRAC * r {
                return Err(bug(format!(
                    "{room}: ring discs {i} and {} are {d} apart, not below R_a + R_b + 2 r \
                     with margin",
                    (i + 1) % n
                )));
            }
            let (u, v) = (a.center() - c, b.center() - c);
            let cross = u.x * v.y - u.y * v.x;
            if cross.is_nan() || cross <= 0.0 {
                return Err(bug(format!(
                    "{room}: the centre is not strictly left of ring edge {i}"
                )));
            }
            turn += cross.atan2(u.dot(&v));
        }
        if turn.is_nan() || (turn - TAU).abs() >= 1e-9 {
            return Err(bug(format!("{room}: the ring turns by {turn}, not 2 pi")));
        }
        for p in &scene.probes {
            let q = P2::new(p.pose.x, p.pose.y);
            let far = dist(&q, c);
            if p.region.as_deref() == Some(room.as_str()) {
                for i in 0..n {
                    let (a, b) = (ring[i].center(), ring[(i + 1) % n].center());
                    let e = b - a;
                    let left = (e.x * (q.y - a.y) - e.y * (q.x - a.x)) / e.norm();
                    if left.is_nan() || left <= GAP_MARGIN_FRAC * r {
                        return Err(bug(format!(
                            "probe `{}` is not inside the ring polygon of {room}",
                            p.name
                        )));
                    }
                }
            } else if far.is_nan() || far <= lay.room_radius + GAP_MARGIN_FRAC * r {
                return Err(bug(format!(
                    "probe `{}` is not outside the ring circle of {room}",
                    p.name
                )));
            }
        }
        for (j, d) in scene.obstacles.explicit_discs.iter().enumerate() {
            let gap = dist(&d.center(), c) - d.r;
            if gap.is_nan() || gap <= clear {
                return Err(bug(format!(
                    "obstacle disc {j} reaches within {gap} of the centre of {room} (needs {clear})"
                )));
            }
        }
    }
    Ok(())
}

impl Discfield {
    /// The rooms of a `discfield` scene: each room's centre and its ring discs in angular
    /// order (consecutive discs, the last and the first included, are the pairs of the gap
    /// inequality). `None` for a scene that is not a `discfield` family scene.
    pub fn rings(scene: &Scene) -> Option<Vec<(P2, Vec<Disc>)>> {
        let SceneSource::Family { family, params } = &scene.source else {
            return None;
        };
        if family != "discfield" {
            return None;
        }
        let params = FamilyParams {
            spec: scene.name.clone(),
            values: params.clone(),
        };
        let field = Layout::from_params(&params).ok()?.generate(&params).ok()?;
        Some(field.centres.into_iter().zip(field.rings).collect())
    }
}

impl Family for Discfield {
    fn name(&self) -> &'static str {
        "discfield"
    }

    fn description(&self) -> &'static str {
        "a seeded field of obstacle discs of unequal radii: `rooms` closed rings whose gaps are \
         narrower than the object's middle disc, each caging two probes, and `clutter` discs \
         outside; a bar or a disc (discs only)"
    }

    fn parameters(&self) -> Vec<FamilyParam> {
        let p = |key, default: &str, doc| FamilyParam {
            key,
            default: default.to_string(),
            doc,
        };
        vec![
            p(
                "seed",
                "1",
                "seed of the room places, the rings and the clutter",
            ),
            p(
                "object",
                "bar",
                "bar (3 discs of radius r, centres spacing apart, G at the middle one) or disc \
                 (the middle disc alone)",
            ),
            p(
                "rooms",
                "3",
                "number of rooms (rings of discs caging two probes each), at most 64",
            ),
            p(
                "clutter",
                "70",
                "number of clutter discs outside the rooms (may overlap each other)",
            ),
            p(
                "size",
                "40",
                "side of the square field holding the rooms and the clutter centres",
            ),
            p("r", "0.5", "object disc radius"),
            p(
                "spacing",
                "0.8",
                "distance between neighbouring bar disc centres",
            ),
            p("R_min", "0.4", "smallest obstacle disc radius"),
            p(
                "R_max",
                "1.2",
                "largest obstacle disc radius (at least R_min)",
            ),
            p(
                "gap_max",
                "0.8",
                "ring gaps are at most gap_max 2 r (the middle disc's diameter times gap_max); in \
                 (0, 0.99]",
            ),
            p(
                "room_radius",
                "4.0",
                "radius of the circle through a ring's centres; room_radius - R_max must be at \
                 least the object's radius + 1.6 r",
            ),
        ]
    }

    fn build(&self, params: &FamilyParams) -> Result<Scene> {
        let lay = Layout::from_params(params)?;
        let field = lay.generate(params)?;
        let mut explicit: Vec<Disc> = field.rings.iter().flatten().copied().collect();
        explicit.extend(field.clutter.iter().copied());
        let obstacles = Obstacles::new(Vec::new(), explicit, lay.r_max);
        let object = lay.object();
        let rho_obj = object.radius();
        let mut probes = Vec::new();
        let mut regions = Vec::new();
        let mk = |name: String, x: f64, y: f64, theta: f64, region: &str| Probe {
            name,
            pose: Pose::new(x, y, theta),
            region: Some(region.to_string()),
        };
        for (k, c) in field.centres.iter().enumerate() {
            let room = format!("room-{}", k + 1);
            probes.push(mk(format!("{room}-a"), c.x, c.y, 0.0, &room));
            probes.push(mk(
                format!("{room}-b"),
                c.x + lay.probe_offset(),
                c.y,
                1.2,
                &room,
            ));
            regions.push(Region {
                name: room,
                bounded: true,
            });
        }
        let ob = obstacles.bounds();
        let away = rho_obj + OUTSIDE_DISTANCE;
        let (xm, ym) = (0.5 * (ob.xmin + ob.xmax), 0.5 * (ob.ymin + ob.ymax));
        probes.push(mk("out-a".into(), ob.xmax + away, ym, 0.0, "outside"));
        probes.push(mk("out-b".into(), xm, ob.ymin - away, 0.7, "outside"));
        regions.push(Region {
            name: "outside".into(),
            bounded: false,
        });
        let scene = super::shapes::discs_scene(
            self.name(),
            params,
            obstacles,
            object,
            CoverSettings {
                obstacle_radius: lay.r_max,
                object_radius: lay.r,
            },
            probes,
            DesignedTruth {
                regions,
                connected: Vec::new(),
            },
        );
        check_truth_premises(&lay, &field, &scene)?;
        super::shapes::check_probes_free(&scene, 0.0)?;
        Ok(scene)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::BallModel;
    use crate::families::build_family;

    fn rings(spec: &str) -> Vec<(P2, Vec<Disc>)> {
        Discfield::rings(&build_family(spec).unwrap()).unwrap()
    }

    #[test]
    fn degenerate_counts_build() {
        // Clutter only: one unbounded region, no rooms.
        let s = build_family("discfield:rooms=0,clutter=1").unwrap();
        assert_eq!(s.obstacles.explicit_discs.len(), 1);
        assert_eq!(s.truth.regions.len(), 1);
        assert_eq!(s.probes.len(), 2);
        // Rooms only.
        let s = build_family("discfield:rooms=1,clutter=0,object=disc").unwrap();
        assert_eq!(s.truth.component_count(), 2);
        assert_eq!(s.probes.len(), 4);
        assert_eq!(
            Discfield::rings(&s).unwrap()[0].1.len(),
            s.obstacles.explicit_discs.len()
        );
        // Not a discfield scene.
        assert!(Discfield::rings(&build_family("slot").unwrap()).is_none());
    }

    #[test]
    fn same_seed_same_discs_other_seed_other_discs() {
        let a = build_family("discfield").unwrap();
        let b = build_family("discfield:seed=1").unwrap();
        let c = build_family("discfield:seed=2").unwrap();
        assert_eq!(a.obstacles.explicit_discs, b.obstacles.explicit_discs);
        assert_eq!(a.probes, b.probes);
        assert_ne!(a.obstacles.explicit_discs, c.obstacles.explicit_discs);
        // The object does not change the discs.
        let d = build_family("discfield:object=disc").unwrap();
        assert_eq!(a.obstacles.explicit_discs, d.obstacles.explicit_discs);
        assert_eq!(d.object.discs, vec![Disc::new(0.0, 0.0, 0.5)]);
        assert_eq!(a.object.discs[1], Disc::new(0.0, 0.0, 0.5));
    }

    #[test]
    fn radii_are_unequal_and_in_range() {
        let s = build_family("discfield").unwrap();
        let radii: Vec<f64> = s.obstacles.explicit_discs.iter().map(|d| d.r).collect();
        let ring_count: usize = rings("discfield").iter().map(|(_, r)| r.len()).sum();
        assert_eq!(radii.len(), ring_count + 70);
        assert!(radii.iter().all(|&r| (0.4..=1.2).contains(&r)));
        let mut sorted = radii.clone();
        sorted.sort_by(f64::total_cmp);
        sorted.dedup();
        assert_eq!(sorted.len(), radii.len(), "radii repeat");
        assert!(sorted[sorted.len() - 1] - sorted[0] > 0.5, "{sorted:?}");
    }

    #[test]
    fn every_ring_satisfies_the_gap_inequality() {
        for (spec, gap_max) in [
            ("discfield", 0.8),
            ("discfield:seed=2", 0.8),
            ("discfield:seed=3,object=disc", 0.8),
            ("discfield:gap_max=0.99,seed=4", 0.99),
            ("discfield:gap_max=0.05,R_min=0.3,seed=5", 0.05),
            ("discfield:rooms=6,size=60,seed=6", 0.8),
        ] {
            let r = 0.5;
            let probes = build_family(spec)
                .map(|s| s.probes.len())
                .unwrap_or_else(|e| panic!("{spec}: {e}"));
            let rs = rings(spec);
            assert_eq!(probes, 2 * rs.len() + 2, "{spec}");
            for (c, ring) in &rs {
                assert!(ring.len() >= 3, "{spec}");
                for i in 0..ring.len() {
                    let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                    let d = (a.center() - b.center()).norm();
                    assert!(d < a.r + b.r + 2.0 * r - 1e-6 * r, "{spec}: {i}");
                    let gap = d - a.r - b.r;
                    assert!(gap > -1e-9, "{spec}: {i} overlaps");
                    assert!(gap <= gap_max * 2.0 * r + 1e-9, "{spec}: {i}: {gap}");
                    assert!(((a.center() - c).norm() - 4.0).abs() < 1e-9);
                }
            }
        }
    }

    #[test]
    fn room_probes_turn_freely() {
        let s = build_family("discfield").unwrap();
        let ball = BallModel::new(&s);
        for (c, _) in rings("discfield") {
            for k in 0..=60 {
                let th = TAU * k as f64 / 60.0;
                for dx in [0.0, 0.15, 0.3] {
                    let sd = ball.signed_distance(&Pose::new(c.x + dx, c.y, th));
                    assert!(sd > 0.25, "{sd}");
                }
            }
        }
    }

    #[test]
    fn truth_lists_every_room_as_its_own_cage() {
        let s = build_family("discfield").unwrap();
        assert_eq!(s.truth.component_count(), 4);
        for k in 1..=3 {
            let room = format!("room-{k}");
            assert_eq!(s.truth.region(&room).map(|r| r.bounded), Some(true));
            assert_eq!(s.truth.regions_connected(&room, "outside"), Some(false));
        }
        assert_eq!(s.truth.region("outside").map(|r| r.bounded), Some(false));
        let esc = crate::truth::escape_box(&s);
        for p in s.probes.iter().filter(|p| p.name.starts_with("out-")) {
            assert!(!esc.contains(p.pose.x, p.pose.y), "{}", p.name);
        }
    }

    #[test]
    fn bad_parameters_are_named() {
        for (spec, key) in [
            ("discfield:object=box", "object"),
            ("discfield:rooms=65", "rooms"),
            ("discfield:rooms=-1", "rooms"),
            ("discfield:rooms=0,clutter=0", "clutter"),
            ("discfield:clutter=100001", "clutter"),
            ("discfield:size=0", "size"),
            ("discfield:size=10", "size"),
            ("discfield:size=1e7", "size"),
            ("discfield:r=0", "r"),
            ("discfield:spacing=-1", "spacing"),
            ("discfield:R_min=0", "R_min"),
            ("discfield:R_min=1e-4", "R_min"),
            ("discfield:R_max=0.3", "R_max"),
            ("discfield:gap_max=1", "gap_max"),
            ("discfield:gap_max=0", "gap_max"),
            ("discfield:gap_max=nan", "gap_max"),
            ("discfield:room_radius=3", "room_radius"),
            ("discfield:r=1", "room_radius"),
            ("discfield:seed=x", "seed"),
            ("discfield:rooms=20", "rooms"),
            // One room filling the field: no corner is far enough from it for clutter.
            (
                "discfield:object=disc,rooms=1,room_radius=2.5,R_min=1.2,R_max=1.2,size=7.4",
                "size",
            ),
            // Equal radii and tiny gaps: no ring closes.
            ("discfield:R_min=1,R_max=1,gap_max=1e-6", "gap_max"),
        ] {
            let e = build_family(spec).expect_err(spec).to_string();
            assert!(e.contains(&format!("`{key}`")), "{spec}: {e}");
        }
    }
}
