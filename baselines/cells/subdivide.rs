//! Adaptive subdivision of the configuration box into certified leaves (METHOD.md section 5).
//!
//! The box `[xmin, xmax] x [ymin, ymax] x [0, 2 pi)` is addressed by integer coordinates: every
//! axis is cut into `N = 2^31` units, and a cell is a dyadic box `[lo, hi]` of units. Splits
//! halve one axis, so every cell boundary is an exact integer and the adjacency tests of
//! [`super::connect`] are exact. Real coordinates are only computed to label a cell (its centre
//! and half-extents) and to locate a query pose.
//!
//! The tree is stored as flat nodes (8 bytes each) plus one record per leaf; it is built level
//! by level, and each level's children are labelled in parallel and stored in input order, so
//! the result does not depend on the thread count.

use super::label::Labeller;
use crate::error::{Error, Result};
use crate::geometry::Pose;
use rayon::prelude::*;
use std::f64::consts::TAU;

/// Levels of the integer coordinates per axis.
pub const LEVELS: u32 = 31;
/// Units per axis.
pub const N: u32 = 1 << LEVELS;

/// Label of a cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Label {
    /// Every configuration of the closed cell collides (ball model), with margin `tolerance`.
    Full,
    /// Every configuration of the closed cell is free (chosen geometry), with margin.
    Free,
    /// Undecided at the smallest size: maybe free.
    Mixed,
}

/// A dyadic box in integer coordinates (`x`, `y`, `theta`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IBox {
    pub lo: [u32; 3],
    pub hi: [u32; 3],
}

impl IBox {
    pub const ROOT: IBox = IBox {
        lo: [0, 0, 0],
        hi: [N, N, N],
    };

    /// The two halves along `axis` (lower first).
    pub fn split(&self, axis: usize) -> (IBox, IBox) {
        let mid = self.lo[axis] + (self.hi[axis] - self.lo[axis]) / 2;
        let mut a = *self;
        let mut b = *self;
        a.hi[axis] = mid;
        b.lo[axis] = mid;
        (a, b)
    }

    /// Whether the open intervals along `axis` overlap (a shared extent of positive length).
    #[inline]
    pub fn open_overlap(&self, other: &IBox, axis: usize) -> bool {
        self.lo[axis] < other.hi[axis] && other.lo[axis] < self.hi[axis]
    }

    /// Whether the closed box touches the box's x or y boundary (the outside is free).
    pub fn touches_xy_boundary(&self) -> bool {
        self.lo[0] == 0 || self.lo[1] == 0 || self.hi[0] == N || self.hi[1] == N
    }
}

/// Mapping between integer and real coordinates.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    /// Real coordinate of integer 0 on each axis (`theta` starts at 0).
    pub origin: [f64; 3],
    /// Real length of one unit on each axis (`theta` in radians).
    pub unit: [f64; 3],
}

impl Frame {
    pub fn new(xmin: f64, ymin: f64, xmax: f64, ymax: f64) -> Self {
        let n = N as f64;
        Frame {
            origin: [xmin, ymin, 0.0],
            unit: [(xmax - xmin) / n, (ymax - ymin) / n, TAU / n],
        }
    }

    /// Real coordinate of integer coordinate `u` on `axis`.
    #[inline]
    pub fn coord(&self, axis: usize, u: u32) -> f64 {
        self.origin[axis] + u as f64 * self.unit[axis]
    }

    /// Real upper end of the box.
    pub fn max(&self, axis: usize) -> f64 {
        self.coord(axis, N)
    }

    /// Centre pose and half-extents `(hx, hy, htheta)` of a box.
    #[inline]
    pub fn centre_and_half(&self, b: &IBox) -> (Pose, [f64; 3]) {
        let mut c = [0.0; 3];
        let mut h = [0.0; 3];
        for a in 0..3 {
            // hi - lo is a power of two, so the half-extent is exact.
            h[a] = 0.5 * (b.hi[a] - b.lo[a]) as f64 * self.unit[a];
            c[a] = self.coord(a, b.lo[a]) + h[a];
        }
        (Pose::new(c[0], c[1], c[2]), h)
    }

    /// Volume of a box in (x, y, theta radians).
    pub fn volume(&self, b: &IBox) -> f64 {
        (0..3)
            .map(|a| (b.hi[a] - b.lo[a]) as f64 * self.unit[a])
            .product()
    }
}

/// A flat tree node: a split on `kind` (0 = x, 1 = y, 2 = theta) whose children are
/// `link` and `link + 1` (lower half first), or a leaf (`kind == LEAF`) whose record is
/// `leaves[link]`.
#[derive(Clone, Copy, Debug)]
pub struct Node {
    pub link: u32,
    pub kind: u8,
}

pub const LEAF: u8 = 3;

impl Node {
    #[inline]
    pub fn is_leaf(&self) -> bool {
        self.kind == LEAF
    }
}

/// One leaf: its box and label.
#[derive(Clone, Copy, Debug)]
pub struct Leaf {
    pub b: IBox,
    pub label: Label,
}

/// Settings of one subdivision.
#[derive(Clone, Copy, Debug)]
pub struct SubdivisionSettings {
    /// Stop splitting a MIXED cell once its longest extent in the motion metric (x, y,
    /// `rho_split * theta`) is at most this length.
    pub min_extent: f64,
    /// `rho` that converts theta extents to motion lengths for choosing the split axis.
    pub rho_split: f64,
    /// Refuse when more leaves than this would be needed.
    pub max_cells: usize,
}

/// The finished subdivision.
pub struct Subdivision {
    pub frame: Frame,
    pub nodes: Vec<Node>,
    pub leaves: Vec<Leaf>,
    /// Number of levels of the tree (the root is level 0).
    pub depth: usize,
    /// MIXED leaves that could still have been split but reached `min_extent`.
    pub mixed_at_min: usize,
}

/// Longest extent in the motion metric and its axis, among the axes that can still be halved.
fn split_axis(b: &IBox, frame: &Frame, rho: f64) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for a in 0..3 {
        let units = b.hi[a] - b.lo[a];
        if units < 2 {
            continue;
        }
        let mut ext = units as f64 * frame.unit[a];
        if a == 2 {
            ext *= rho;
        }
        if best.is_none_or(|(_, e)| ext > e) {
            best = Some((a, ext));
        }
    }
    best
}

/// Subdivides the box of `frame`: labels the root, splits every MIXED cell along its longest
/// motion extent until it is at most `min_extent` long. Fails with `Error::Refused` (naming
/// `max_cells`) before the leaf count would exceed `max_cells`.
pub fn subdivide(
    frame: Frame,
    labeller: &Labeller,
    settings: &SubdivisionSettings,
    refuse: impl Fn(String) -> Error,
) -> Result<Subdivision> {
    let mut nodes = vec![Node {
        link: 0,
        kind: LEAF,
    }];
    let mut leaves: Vec<Leaf> = Vec::new();
    let mut mixed_at_min = 0usize;
    let root = IBox::ROOT;
    let mut level: Vec<(u32, IBox, Label)> = vec![(0, root, labeller.label(&frame, &root))];
    let mut depth = 0usize;
    let mut next: Vec<(u32, IBox)> = Vec::new();
    while !level.is_empty() {
        depth += 1;
        next.clear();
        for &(id, b, label) in &level {
            let axis = if label == Label::Mixed {
                match split_axis(&b, &frame, settings.rho_split) {
                    Some((a, ext)) if ext > settings.min_extent => Some(a),
                    _ => {
                        mixed_at_min += 1;
                        None
                    }
                }
            } else {
                None
            };
            match axis {
                None => {
                    nodes[id as usize] = Node {
                        link: leaves.len() as u32,
                        kind: LEAF,
                    };
                    leaves.push(Leaf { b, label });
                }
                Some(a) => {
                    let first = nodes.len() as u32;
                    nodes[id as usize] = Node {
                        link: first,
                        kind: a as u8,
                    };
                    nodes.push(Node {
                        link: 0,
                        kind: LEAF,
                    });
                    nodes.push(Node {
                        link: 0,
                        kind: LEAF,
                    });
                    let (lo, hi) = b.split(a);
                    next.push((first, lo));
                    next.push((first + 1, hi));
                }
            }
        }
        let pending = leaves.len() + next.len();
        if pending > settings.max_cells || nodes.len() > u32::MAX as usize / 2 {
            return Err(refuse(format!(
                "the subdivision needs more than max_cells = {} leaves (at least {} at level \
                 {}); raise max_cells or min_cell",
                settings.max_cells, pending, depth
            )));
        }
        let labels: Vec<Label> = next
            .par_iter()
            .with_min_len(256)
            .map(|(_, b)| labeller.label(&frame, b))
            .collect();
        level.clear();
        level.extend(next.iter().zip(labels).map(|(&(id, b), l)| (id, b, l)));
    }
    Ok(Subdivision {
        frame,
        nodes,
        leaves,
        depth,
        mixed_at_min,
    })
}

impl Subdivision {
    /// Leaves whose closed box, grown by `slack` (real units per axis), contains the point;
    /// `theta` must lie in `[-slack, 2 pi + slack]`. Calls `f` with each leaf index.
    pub fn leaves_near(&self, p: [f64; 3], slack: [f64; 3], f: &mut impl FnMut(usize)) {
        let mut stack: Vec<(u32, IBox)> = vec![(0, IBox::ROOT)];
        while let Some((id, b)) = stack.pop() {
            let node = self.nodes[id as usize];
            if node.is_leaf() {
                f(node.link as usize);
                continue;
            }
            let a = node.kind as usize;
            let (lo, hi) = b.split(a);
            let s = self.frame.coord(a, lo.hi[a]);
            if p[a] >= s - slack[a] {
                stack.push((node.link + 1, hi));
            }
            if p[a] <= s + slack[a] {
                stack.push((node.link, lo));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_halves_exactly() {
        let (a, b) = IBox::ROOT.split(2);
        assert_eq!(a.hi[2], N / 2);
        assert_eq!(b.lo[2], N / 2);
        assert_eq!(b.hi[2], N);
        assert!(a.open_overlap(&b, 0) && !a.open_overlap(&b, 2));
    }

    #[test]
    fn frame_maps_ends_and_volume() {
        let f = Frame::new(-2.0, 1.0, 6.0, 5.0);
        assert_eq!(f.coord(0, 0), -2.0);
        assert_eq!(f.max(0), 6.0);
        assert_eq!(f.max(1), 5.0);
        assert_eq!(f.max(2), TAU);
        let (c, h) = f.centre_and_half(&IBox::ROOT);
        assert_eq!([c.x, c.y, c.theta], [2.0, 3.0, TAU / 2.0]);
        assert_eq!(h, [4.0, 2.0, TAU / 2.0]);
        assert!((f.volume(&IBox::ROOT) - 8.0 * 4.0 * TAU).abs() < 1e-12);
    }

    #[test]
    fn split_axis_prefers_longest_motion_extent() {
        let f = Frame::new(0.0, 0.0, 10.0, 4.0);
        // theta extent 2 pi * rho = 6.28 rho: with rho = 1 x (10) is longest, with rho = 2 theta.
        assert_eq!(split_axis(&IBox::ROOT, &f, 1.0).unwrap().0, 0);
        assert_eq!(split_axis(&IBox::ROOT, &f, 2.0).unwrap().0, 2);
        // A box one unit wide everywhere cannot be split.
        let unit = IBox {
            lo: [5, 5, 5],
            hi: [6, 6, 6],
        };
        assert!(split_axis(&unit, &f, 1.0).is_none());
    }
}
