//! Seeded samples of a box in (x, y, theta): uniform (ChaCha8) or Halton (bases 2, 3, 5 with a
//! seeded Cranley-Patterson shift).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Which point set to draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampler {
    Uniform,
    Halton,
}

impl Sampler {
    pub fn name(&self) -> &'static str {
        match self {
            Sampler::Uniform => "uniform",
            Sampler::Halton => "halton",
        }
    }
}

/// Van der Corput radical inverse of `i` in `base`.
fn radical_inverse(mut i: u64, base: u64) -> f64 {
    let inv = 1.0 / base as f64;
    let mut f = inv;
    let mut x = 0.0;
    while i > 0 {
        x += (i % base) as f64 * f;
        i /= base;
        f *= inv;
    }
    x
}

/// `n` points of the box `[lo, hi)`, deterministic in `seed`.
pub fn sample_box(
    sampler: Sampler,
    n: usize,
    seed: u64,
    lo: [f64; 3],
    hi: [f64; 3],
) -> Vec<[f64; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let span: [f64; 3] = std::array::from_fn(|k| hi[k] - lo[k]);
    let place = |u: [f64; 3]| -> [f64; 3] { std::array::from_fn(|k| lo[k] + u[k] * span[k]) };
    match sampler {
        Sampler::Uniform => (0..n)
            .map(|_| {
                place([
                    rng.random::<f64>(),
                    rng.random::<f64>(),
                    rng.random::<f64>(),
                ])
            })
            .collect(),
        Sampler::Halton => {
            let shift: [f64; 3] = std::array::from_fn(|_| rng.random::<f64>());
            let bases = [2u64, 3, 5];
            (0..n as u64)
                .map(|i| {
                    place(std::array::from_fn(|k| {
                        let u = radical_inverse(i + 1, bases[k]) + shift[k];
                        if u >= 1.0 {
                            u - 1.0
                        } else {
                            u
                        }
                    }))
                })
                .collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radical_inverse_values() {
        assert_eq!(radical_inverse(1, 2), 0.5);
        assert_eq!(radical_inverse(3, 2), 0.75);
        assert!((radical_inverse(5, 3) - (2.0 / 3.0 + 1.0 / 9.0)).abs() < 1e-15);
    }

    #[test]
    fn samples_stay_in_the_box_and_depend_on_the_seed() {
        let lo = [-1.0, 2.0, 0.0];
        let hi = [3.0, 5.0, 6.0];
        for s in [Sampler::Uniform, Sampler::Halton] {
            let a = sample_box(s, 500, 1, lo, hi);
            assert_eq!(a.len(), 500);
            assert!(a
                .iter()
                .all(|p| (0..3).all(|k| p[k] >= lo[k] && p[k] < hi[k])));
            assert_eq!(a, sample_box(s, 500, 1, lo, hi));
            assert_ne!(a, sample_box(s, 500, 2, lo, hi));
        }
    }

    #[test]
    fn halton_fills_octants_evenly() {
        let a = sample_box(Sampler::Halton, 800, 0, [0.0; 3], [1.0; 3]);
        let mut counts = [0usize; 8];
        for p in &a {
            let o = (p[0] >= 0.5) as usize
                | ((p[1] >= 0.5) as usize) << 1
                | ((p[2] >= 0.5) as usize) << 2;
            counts[o] += 1;
        }
        assert!(
            counts.iter().all(|&c| (90..=110).contains(&c)),
            "{counts:?}"
        );
    }
}
