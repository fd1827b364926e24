//! Designed passage widths (METHOD.md section 3, "Narrow passages") of straight passages
//! between two parallel wall faces, measured on the scene's own ball model.
//!
//! The families whose bottleneck is a straight passage (corridor, ring openings, maze doors)
//! state its width through [`straight_passage`]. The inner cover does not make the wall discs
//! tangent to the faces: every cover disc centre keeps `R (1 + 1e-6)` from every edge, the
//! face samples sit `1e-9` beyond that (`src/cover.rs`), and interior-grid discs may land
//! anywhere from the keep distance on. So the width is not computed from the nominal faces but
//! from the discs, as two numbers that must agree:
//!
//! - **lower** (a path that keeps it): the object's discs on the centre line (the bar along
//!   the axis) are at least `|v_j| - R_j` from every wall disc `j` beside the passage (`v` its
//!   offset from the centre line), so they keep `min_j (|v_j| - R_j) - r`;
//! - **upper** (no path keeps more): every object disc centre crosses the cross-section
//!   `u = u_p` through a disc `p` of one wall; there it lies between `p` and a disc `q` of the
//!   other wall whose axial position differs by `du`, and its clearance is at most
//!   `((v_p - R_p) + (-v_q - R_q) + du) / 2 - r` (the two distances sum to at most
//!   `v_p - v_q + du`; the walls are solid beyond the discs, so it cannot pass outside them).
//!
//! A width is stated only when the two agree to [`AGREE`] times the passage's half-width
//! (they differ by the cover's placement slack, about `1e-9 R`); it is the lower one.

use crate::geometry::{Disc, P2, V2};

/// Largest relative difference between the lower and the upper value of a stated width.
pub(crate) const AGREE: f64 = 1e-7;

/// A straight passage: its faces are the lines `v = +-half_width` for `|u| <= half_length`,
/// in the frame of `centre` and the unit `axis` (`u` along it, `v` to its left).
#[derive(Clone, Copy, Debug)]
pub(crate) struct StraightPassage {
    pub centre: P2,
    pub axis: V2,
    pub half_width: f64,
    pub half_length: f64,
}

/// The two values of [`straight_passage`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PassageWidth {
    /// Clearance kept by the object's discs on the centre line (a path keeps it).
    pub lower: f64,
    /// No path keeps more (the cross-section argument).
    pub upper: f64,
}

impl PassageWidth {
    /// The stated width, when the two values agree (see the module doc).
    pub fn stated(&self, half_width: f64) -> Option<f64> {
        let ok = self.lower > 0.0
            && self.upper >= self.lower
            && self.upper - self.lower <= AGREE * half_width.max(f64::MIN_POSITIVE);
        ok.then_some(self.lower)
    }
}

/// The ball-model width of a straight passage for object discs of radius `r` (the largest
/// object disc radius), from the obstacle discs beside it; `None` when a wall has no disc
/// beside the passage or a disc lies inside it.
pub(crate) fn straight_passage(
    discs: &[Disc],
    p: &StraightPassage,
    r: f64,
) -> Option<PassageWidth> {
    let normal = V2::new(-p.axis.y, p.axis.x);
    // Discs beside the passage: axially within the faces' span, laterally on either side.
    let mut plus: Vec<(f64, f64)> = Vec::new(); // (u, v - R)
    let mut minus: Vec<(f64, f64)> = Vec::new(); // (u, -v - R)
    let reach = 4.0 * p.half_width + 4.0 * r;
    for d in discs {
        let rel = d.center() - p.centre;
        let (u, v) = (rel.dot(&p.axis), rel.dot(&normal));
        if u.abs() > p.half_length || v.abs() > reach + d.r {
            continue;
        }
        if v.abs() - d.r < p.half_width * (1.0 - 1e-6) {
            // A disc reaching into the passage: it is not a clean straight passage.
            return None;
        }
        if v > 0.0 {
            plus.push((u, v - d.r));
        } else {
            minus.push((u, -v - d.r));
        }
    }
    if plus.is_empty() || minus.is_empty() {
        return None;
    }
    let lower = plus
        .iter()
        .chain(minus.iter())
        .map(|&(_, g)| g)
        .fold(f64::INFINITY, f64::min)
        - r;
    // Every pair of discs on opposite sides (the passages have a few hundred at most).
    let mut upper = f64::INFINITY;
    for &(u, gp) in &plus {
        for &(uq, gq) in &minus {
            upper = upper.min(0.5 * (gp + gq + (u - uq).abs()) - r);
        }
    }
    Some(PassageWidth { lower, upper })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn passage() -> StraightPassage {
        StraightPassage {
            centre: P2::new(0.0, 0.0),
            axis: V2::new(1.0, 0.0),
            half_width: 1.0,
            half_length: 5.0,
        }
    }

    #[test]
    fn tangent_walls_give_the_exact_width() {
        // Discs of radius 0.5 tangent to the faces y = +-1 from outside, 0.25 apart.
        let mut discs = Vec::new();
        for k in -20..=20 {
            let x = 0.25 * k as f64;
            discs.push(Disc::new(x, 1.5, 0.5));
            discs.push(Disc::new(x, -1.5, 0.5));
        }
        let w = straight_passage(&discs, &passage(), 0.6).unwrap();
        assert!((w.lower - 0.4).abs() < 1e-12, "{w:?}");
        assert!((w.upper - 0.4).abs() < 1e-12, "{w:?}");
        assert_eq!(w.stated(1.0), Some(w.lower));
    }

    #[test]
    fn staggered_walls_are_not_stated() {
        // The two walls' discs half a spacing apart: the upper value exceeds the lower one.
        let mut discs = Vec::new();
        for k in -10..=10 {
            let x = 0.5 * k as f64;
            discs.push(Disc::new(x, 1.5, 0.5));
            discs.push(Disc::new(x + 0.25, -1.5, 0.5));
        }
        let w = straight_passage(&discs, &passage(), 0.6).unwrap();
        assert!(w.upper > w.lower + 0.1, "{w:?}");
        assert_eq!(w.stated(1.0), None);
    }

    #[test]
    fn a_disc_inside_the_passage_or_a_missing_wall_gives_nothing() {
        let mut discs = vec![Disc::new(0.0, 1.5, 0.5), Disc::new(0.0, -1.5, 0.5)];
        assert!(straight_passage(&discs, &passage(), 0.6).is_some());
        discs.push(Disc::new(2.0, 0.0, 0.3));
        assert!(straight_passage(&discs, &passage(), 0.6).is_none());
        assert!(straight_passage(&discs[..1], &passage(), 0.6).is_none());
    }
}
