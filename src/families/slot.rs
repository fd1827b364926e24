//! `slot`: a bar in a closed box whose only exit is a straight slot of width `2 r + 2 kappa`;
//! the adversary's scene for the slice shrink (issue 13). Everything is discs: the explicit
//! obstacle discs are the real geometry.
//!
//! In a local frame the slot runs along the x axis from `x = 0` to `x = l`; it is bounded by
//! two rows of wall discs whose centres sit at `y = +-(r + kappa + R_i)` with spacing at most
//! `min(0.1, R / 2)`, so every wall disc's top touches the lines `y = +-(r + kappa)`. The box is closed by
//! rows of discs (overlapping neighbours, no gaps) around `x in [-W, -R], |y| <= H`, its right
//! wall at `x = 0` open only for the slot. The object is `discs` discs of radius `r` on a
//! line, centres `spacing` apart (G at their middle, `rho = (discs - 1) spacing / 2`); the slot
//! is `l = (discs - 1) spacing + 0.5` long, so every disc of the bar sits in it at once. The
//! scene is then rotated by `angle` (the slot's direction) and shifted by `(offset, offset)`.
//!
//! **Designed truth (the discs).**
//! - `kappa > 0`: the probes in the box **escape**. The bar at `theta = angle` on the slot's
//!   axis slides out with clearance `kappa` at every wall-disc top and more in between; the
//!   path is [`slot_escape_path`], which the tests check with the independent checker.
//! - `kappa < 0`: the probes in the box are **caged**. Every bar disc must cross the line
//!   `x = 0` inside the slot (the box is closed elsewhere), where the wall discs at
//!   `(0, +-(r + kappa + R))` leave a gap `2 r + 2 kappa < 2 r`.
//! - `|kappa| <= 64 eps_machine (|offset| + extent)`: no truth (probes carry no region), since
//!   the coordinates' rounding could decide it.
//!
//! Why it is adversarial: the bar fits the slot only within about `kappa / rho` of the slot's
//! direction. With the slot at a slice boundary (`boundary = s` adds `pi / s` to `angle`: with
//! `angle = 2 pi k / s`, the boundary of tight-mode slices k and k + 1; `angle = 0` alone is
//! the seam theta = 0 = 2 pi), each neighbouring
//! slice's core sits `h = pi / s` away from it and passes only because the core shrinks by the
//! full `2 sin(h / 2) rho`: half of it blocks the slot and proves a false cage.

use super::{Family, FamilyParam, FamilyParams};
use crate::error::Result;
use crate::geometry::{Disc, Pose, P2};
use crate::scene::{
    CoverSettings, DesignedTruth, Object, Obstacles, Probe, ReferencePoint, Region, Scene,
    SceneSource,
};
use rand::{Rng, SeedableRng};
use std::f64::consts::{FRAC_PI_2, PI};

/// Largest distance between neighbouring wall-disc centres (and at most `R / 2`, so that
/// neighbours overlap whatever the jitter).
const WALL_SPACING: f64 = 0.1;

pub struct Slot;

/// The resolved geometry of one slot scene, in its local frame.
struct Layout {
    kappa: f64,
    r: f64,
    n: usize,
    spacing: f64,
    big_r: f64,
    jitter: f64,
    seed: u64,
    angle: f64,
    offset: f64,
    /// Slot length, box interior `x in [-w, -big_r]`, `|y| <= h`.
    l: f64,
    w: f64,
    h: f64,
}

impl Layout {
    fn from_params(params: &FamilyParams) -> Result<Layout> {
        let kappa = params.f64("kappa")?;
        let r = params.positive("r")?;
        let n = params.usize("discs")?;
        let spacing = params.positive("spacing")?;
        let big_r = params.positive("R")?;
        let jitter = params.f64("jitter")?;
        let seed = params.u64("seed")?;
        let boundary = params.usize("boundary")?;
        let offset = params.f64("offset")?;
        if !(1..=5).contains(&n) {
            return Err(params.reject("discs", "must be 1 to 5"));
        }
        if kappa.abs() >= 0.5 * r {
            return Err(params.reject(
                "kappa",
                format!("|kappa| must be below r / 2 = {}", 0.5 * r),
            ));
        }
        if !(0.0..0.5).contains(&jitter) {
            return Err(params.reject("jitter", "must be in [0, 0.5)"));
        }
        if offset.abs() > 1e9 {
            return Err(params.reject("offset", "|offset| must be at most 1e9"));
        }
        let angle = params.f64("angle")?
            + if boundary > 0 {
                PI / boundary as f64
            } else {
                0.0
            };
        let half = 0.5 * (n - 1) as f64 * spacing + r;
        Ok(Layout {
            kappa,
            r,
            n,
            spacing,
            big_r,
            jitter,
            seed,
            angle,
            offset,
            l: (n - 1) as f64 * spacing + 0.5,
            w: 4.0 * half + 2.0 + big_r,
            h: half + 1.0,
        })
    }

    /// Local frame to the scene's frame.
    fn place(&self, x: f64, y: f64) -> P2 {
        let (s, c) = self.angle.sin_cos();
        P2::new(self.offset + c * x - s * y, self.offset + s * x + c * y)
    }

    fn pose(&self, x: f64, y: f64, theta: f64) -> Pose {
        let p = self.place(x, y);
        Pose::new(p.x, p.y, theta + self.angle)
    }

    /// Whether the designed truth is given (see the module documentation).
    fn known(&self) -> bool {
        let extent = self.w + self.l + 2.0 * self.big_r;
        self.kappa.abs() > 64.0 * f64::EPSILON * (self.offset.abs() * 2f64.sqrt() + extent)
    }

    /// The wall discs, in the local frame.
    fn walls(&self) -> Vec<Disc> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(self.seed);
        let mut radius = || self.big_r * (1.0 - self.jitter * rng.random::<f64>());
        let mut out = Vec::new();
        // Points from a to b (both included), at most WALL_SPACING apart.
        let step = WALL_SPACING.min(0.5 * self.big_r);
        let row = |a: [f64; 2], b: [f64; 2]| -> Vec<[f64; 2]> {
            let len = (b[0] - a[0]).hypot(b[1] - a[1]);
            let k = ((len / step).ceil() as usize).max(1);
            (0..=k)
                .map(|i| {
                    let t = i as f64 / k as f64;
                    [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
                })
                .collect()
        };
        let (r, kappa, l, w, h) = (self.r, self.kappa, self.l, self.w, self.h);
        for sign in [1.0, -1.0] {
            // Slot walls: every disc's top on y = +-(r + kappa).
            for p in row([0.0, 0.0], [l, 0.0]) {
                let rr = radius();
                out.push(Disc::new(p[0], sign * (r + kappa + rr), rr));
            }
            // The box's right wall (x = 0, centres outside the interior x <= -R), from the
            // slot wall to the top (bottom) wall.
            let y0 = r + kappa + self.big_r + step;
            for p in row([0.0, y0], [0.0, h + self.big_r]) {
                out.push(Disc::new(p[0], sign * p[1], radius()));
            }
            // Top (bottom) wall: centres R outside y = +-h.
            for p in row([-w - self.big_r, h], [0.0, h]) {
                let rr = radius();
                out.push(Disc::new(p[0], sign * (p[1] + rr), rr));
            }
        }
        // Left wall: centres R outside x = -w.
        for p in row([-w, -h - self.big_r], [-w, h + self.big_r]) {
            let rr = radius();
            out.push(Disc::new(p[0] - rr, p[1], rr));
        }
        out
    }

    fn object(&self) -> Object {
        let span = (self.n - 1) as f64 * self.spacing;
        let discs = (0..self.n)
            .map(|i| Disc::new(-0.5 * span + i as f64 * self.spacing, 0.0, self.r))
            .collect();
        Object::from_input(discs, None, None, ReferencePoint::Enclosing)
    }

    /// Centre of the box interior, local frame.
    fn box_centre(&self) -> [f64; 2] {
        [-0.5 * (self.w + self.big_r), 0.0]
    }
}

impl Family for Slot {
    fn name(&self) -> &'static str {
        "slot"
    }

    fn description(&self) -> &'static str {
        "a bar in a closed box of wall discs whose only exit is a slot of width 2 r + 2 kappa, \
         its direction at a slice boundary or the seam: escapes iff kappa > 0 (the shrink's \
         adversary; discs only)"
    }

    fn parameters(&self) -> Vec<FamilyParam> {
        let p = |key, default: &str, doc| FamilyParam {
            key,
            default: default.to_string(),
            doc,
        };
        vec![
            p(
                "kappa",
                "0.001",
                "slot width minus the bar's width 2 r, halved (negative: blocked); |kappa| < r / 2",
            ),
            p(
                "angle",
                "0",
                "the slot's direction in radians (0: the seam theta = 0 = 2 pi)",
            ),
            p(
                "boundary",
                "0",
                "if s > 0: pi / s is added to angle (with angle = 2 pi k / s: the boundary of tight-mode slices k and k + 1 of s slices)",
            ),
            p(
                "offset",
                "0",
                "the whole scene shifted by (offset, offset); |offset| <= 1e9",
            ),
            p("discs", "2", "object discs on a line (1 to 5)"),
            p("spacing", "1", "distance between neighbouring object disc centres"),
            p("r", "0.5", "object disc radius"),
            p("R", "0.5", "wall disc radius (wall centres at most min(0.1, R / 2) apart)"),
            p(
                "jitter",
                "0",
                "wall disc radii drawn in [R (1 - jitter), R] (unequal radii; the slot keeps its width)",
            ),
            p("seed", "1", "seed of the radii (jitter > 0)"),
        ]
    }

    fn build(&self, params: &FamilyParams) -> Result<Scene> {
        let lay = Layout::from_params(params)?;
        let explicit: Vec<Disc> = lay
            .walls()
            .into_iter()
            .map(|d| {
                let c = lay.place(d.x, d.y);
                Disc::new(c.x, c.y, d.r)
            })
            .collect();
        let known = lay.known();
        let inside = known.then_some("box");
        let outside = known.then_some("outside");
        let [cx, cy] = lay.box_centre();
        let out_x = lay.l + lay.big_r + 2.0 * lay.h;
        let mk = |name: &str, x: f64, y: f64, th: f64, region: Option<&str>| Probe {
            name: name.to_string(),
            pose: lay.pose(x, y, th),
            region: region.map(str::to_string),
        };
        let probes = vec![
            mk("in-a", cx, cy, FRAC_PI_2, inside),
            mk("in-b", cx - 0.3, cy + 0.2, 1.0, inside),
            mk("out", out_x, 0.0, 0.5, outside),
        ];
        let truth = if known {
            DesignedTruth {
                regions: vec![
                    Region {
                        name: "box".into(),
                        bounded: lay.kappa < 0.0,
                    },
                    Region {
                        name: "outside".into(),
                        bounded: false,
                    },
                ],
                connected: Vec::new(),
            }
        } else {
            DesignedTruth::default()
        };
        let obstacles = Obstacles::new(Vec::new(), explicit, lay.big_r);
        let object = lay.object();
        let scene = super::shapes::discs_scene(
            self.name(),
            params,
            obstacles,
            object,
            CoverSettings {
                obstacle_radius: lay.big_r,
                object_radius: lay.r,
            },
            probes,
            truth,
        );
        super::shapes::check_probes_free(&scene, 0.0)?;
        Ok(scene)
    }
}

/// The designed escape of probe `in-a` of a `slot` scene (`kappa > 0`): turn in place to the
/// slot's direction, slide along its axis out of the box and past the escape box. `None` for
/// a scene that is not a `slot` family scene.
pub fn slot_escape_path(scene: &Scene) -> Option<Vec<Pose>> {
    let SceneSource::Family { family, params } = &scene.source else {
        return None;
    };
    if family != "slot" {
        return None;
    }
    let lay = Layout::from_params(&FamilyParams {
        spec: scene.name.clone(),
        values: params.clone(),
    })
    .ok()?;
    let [cx, cy] = lay.box_centre();
    let far = lay.l + 2.0 * lay.big_r + 2.0 * scene.object.diam() + 2.0;
    Some(vec![
        lay.pose(cx, cy, FRAC_PI_2),
        lay.pose(cx, cy, 0.0),
        lay.pose(far, 0.0, 0.0),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::BallModel;
    use crate::families::build_family;

    #[test]
    fn slot_walls_touch_the_slot_lines() {
        let s = build_family("slot:kappa=0.01,jitter=0.3,seed=4").unwrap();
        let ball = BallModel::new(&s);
        // The bar on the slot's axis has clearance kappa (up to rounding) at a wall top.
        let c = ball.signed_distance(&Pose::new(0.5, 0.0, 0.0));
        assert!((c - 0.01).abs() < 1e-12, "{c}");
        // Tilted by 4 kappa / rho it collides there.
        assert!(ball.signed_distance(&Pose::new(0.5, 0.0, 0.04)) < 0.0);
    }

    #[test]
    fn truth_follows_the_sign_of_kappa_and_vanishes_near_zero() {
        let open = build_family("slot:kappa=1e-6,boundary=64,offset=1e7").unwrap();
        assert!(!open.truth.region("box").unwrap().bounded);
        let shut = build_family("slot:kappa=-1e-6").unwrap();
        assert!(shut.truth.region("box").unwrap().bounded);
        let unsure = build_family("slot:kappa=1e-12,offset=1e7").unwrap();
        assert!(unsure.truth.regions.is_empty());
        assert!(build_family("slot:kappa=0.3").is_err());
        assert!(build_family("slot:discs=0").is_err());
    }
}
