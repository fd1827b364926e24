//! Components of the non-FULL leaves (METHOD.md section 5).
//!
//! Two leaves are joined iff they share a 2-D face patch of positive area: along one axis the
//! upper end of one is the lower end of the other (theta wraps: `2 pi` meets `0`), and along the
//! other two axes their open intervals overlap. Leaves whose box touches the x or y boundary
//! of the box are joined to infinity (the outside of the box is free and connected).
//!
//! **Why face adjacency is sound** (no free path is lost by ignoring edge and corner contacts).
//! Let a free path pass through a point `p` of the box. The leaves are closed, finitely many and
//! cover the box, so a small ball `U` around `p` meets only leaves that contain `p`. None of
//! them is FULL (a FULL leaf collides at every point of its closed box, `p` included). `U` minus
//! the leaves' edges (a finite union of segments, codimension 2) is connected. Take `K` = the
//! leaves containing `p` that are face-connected to one of them, `L` = the others; the parts of
//! `U \ edges` covered by `K` and by `L` are relatively closed and cover it. A point in both lies
//! on no edge, so it is interior to a face of a leaf of `K` and of a leaf of `L`, and those two
//! leaves then share a neighbourhood of that point in the face, a patch of positive area: they
//! are face-adjacent, a contradiction. Hence `L` is empty, every leaf the path can visit near
//! `p` is face-connected, and by compactness of the path every leaf it visits lies in one
//! component. A path leaving the box leaves through a point of a leaf with a face on the
//! boundary, which is joined to infinity. The same argument holds across the theta seam.
//! (The identification of `2 pi` with the float `TAU` leaves a seam of width ~2.4e-16 rad,
//! inside every FULL leaf's margin `tol`.)
//!
//! Adjacent pairs are enumerated on the tree, without a search of all pairs: every split
//! node's two children share the split plane, and `face_pairs` walks down both sides of that
//! plane keeping only subtrees that overlap across it, stopping at FULL leaves; the theta seam
//! is the root's top face against the root's bottom face.

use super::subdivide::{IBox, Label, Subdivision};

/// Union-find with path halving and union by size.
pub struct UnionFind {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl UnionFind {
    pub fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n as u32).collect(),
            size: vec![1; n],
        }
    }

    pub fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let p = self.parent[self.parent[x as usize] as usize];
            self.parent[x as usize] = p;
            x = p;
        }
        x
    }

    pub fn union(&mut self, a: u32, b: u32) {
        let (a, b) = (self.find(a), self.find(b));
        if a == b {
            return;
        }
        let (big, small) = if self.size[a as usize] >= self.size[b as usize] {
            (a, b)
        } else {
            (b, a)
        };
        self.parent[small as usize] = big;
        self.size[big as usize] += self.size[small as usize];
    }
}

/// The components of a subdivision's leaves.
pub struct Components {
    /// Component of each leaf, `u32::MAX` for FULL leaves.
    pub of_leaf: Vec<u32>,
    /// The component joined to infinity.
    pub infinity: u32,
    /// Number of components (including the one of infinity).
    pub count: usize,
    /// Face-adjacent pairs of non-FULL leaves found.
    pub adjacencies: usize,
}

pub const NO_COMPONENT: u32 = u32::MAX;

struct Walker<'a> {
    sub: &'a Subdivision,
    uf: UnionFind,
    adjacencies: usize,
}

impl Walker<'_> {
    /// Joins every pair of non-FULL leaves `(u, v)`, `u` under node `a` and `v` under node
    /// `b`, that share a face patch across the plane where `a`'s upper end on `axis` meets `b`'s
    /// lower end. Precondition: `ab` and `bb` overlap (open intervals) on the other two axes.
    fn face_pairs(&mut self, a: u32, ab: IBox, b: u32, bb: IBox, axis: usize) {
        let na = self.sub.nodes[a as usize];
        let nb = self.sub.nodes[b as usize];
        if na.is_leaf() && self.sub.leaves[na.link as usize].label == Label::Full {
            return;
        }
        if nb.is_leaf() && self.sub.leaves[nb.link as usize].label == Label::Full {
            return;
        }
        if !na.is_leaf() {
            let s = na.kind as usize;
            let (lo, hi) = ab.split(s);
            if s == axis {
                self.face_pairs(na.link + 1, hi, b, bb, axis);
            } else {
                if lo.open_overlap(&bb, s) {
                    self.face_pairs(na.link, lo, b, bb, axis);
                }
                if hi.open_overlap(&bb, s) {
                    self.face_pairs(na.link + 1, hi, b, bb, axis);
                }
            }
        } else if !nb.is_leaf() {
            let s = nb.kind as usize;
            let (lo, hi) = bb.split(s);
            if s == axis {
                self.face_pairs(a, ab, nb.link, lo, axis);
            } else {
                if lo.open_overlap(&ab, s) {
                    self.face_pairs(a, ab, nb.link, lo, axis);
                }
                if hi.open_overlap(&ab, s) {
                    self.face_pairs(a, ab, nb.link + 1, hi, axis);
                }
            }
        } else {
            self.adjacencies += 1;
            self.uf.union(na.link, nb.link);
        }
    }
}

/// Components of the non-FULL leaves by face adjacency, with infinity.
pub fn connect(sub: &Subdivision) -> Components {
    let n = sub.leaves.len();
    let inf = n as u32;
    let mut w = Walker {
        sub,
        uf: UnionFind::new(n + 1),
        adjacencies: 0,
    };
    for (i, leaf) in sub.leaves.iter().enumerate() {
        if leaf.label != Label::Full && leaf.b.touches_xy_boundary() {
            w.uf.union(i as u32, inf);
        }
    }
    // Split planes of every internal node.
    let mut stack: Vec<(u32, IBox)> = vec![(0, IBox::ROOT)];
    while let Some((id, b)) = stack.pop() {
        let node = sub.nodes[id as usize];
        if node.is_leaf() {
            continue;
        }
        let s = node.kind as usize;
        let (lo, hi) = b.split(s);
        w.face_pairs(node.link, lo, node.link + 1, hi, s);
        stack.push((node.link + 1, hi));
        stack.push((node.link, lo));
    }
    // The theta seam: the root's top face (2 pi) against its bottom face (0).
    w.face_pairs(0, IBox::ROOT, 0, IBox::ROOT, 2);

    let mut uf = w.uf;
    let mut id_of_root = vec![NO_COMPONENT; n + 1];
    let mut of_leaf = vec![NO_COMPONENT; n];
    let mut count = 0u32;
    for (i, leaf) in sub.leaves.iter().enumerate() {
        if leaf.label == Label::Full {
            continue;
        }
        let r = uf.find(i as u32) as usize;
        if id_of_root[r] == NO_COMPONENT {
            id_of_root[r] = count;
            count += 1;
        }
        of_leaf[i] = id_of_root[r];
    }
    let r = uf.find(inf) as usize;
    if id_of_root[r] == NO_COMPONENT {
        id_of_root[r] = count;
        count += 1;
    }
    Components {
        of_leaf,
        infinity: id_of_root[r],
        count: count as usize,
        adjacencies: w.adjacencies,
    }
}
