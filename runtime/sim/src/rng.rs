//! A small seeded random generator (xoshiro256++ seeded through SplitMix64) and Gaussian
//! samples (the ziggurat of Marsaglia and Tsang, 2000, in Doornik's 2005 form): bit for
//! bit the same sequence for the same seed on every platform, with no dependency whose
//! algorithm might change under us. The ziggurat's tables and its rare exact branches use
//! the pure-Rust libm, not the platform's, for the same reason. It replaced Box–Muller,
//! whose logarithm, square root and sine–cosine per pair were half the sensors' cost.

use std::sync::OnceLock;

#[derive(Clone, Debug)]
pub struct Rng {
    s: [u64; 4],
    /// The ziggurat's tables, looked up once.
    tables: &'static Ziggurat,
}

fn splitmix(x: &mut u64) -> u64 {
    *x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Layers of the ziggurat.
const LAYERS: usize = 128;
/// Where the base layer's tail starts, and each layer's area (Marsaglia and Tsang's
/// constants for 128 layers).
const TAIL_START: f64 = 3.442_619_855_899;
const LAYER_AREA: f64 = 9.912_563_035_262_17e-3;

/// The layers' right edges x₀ > x₁ = R > … > x₁₂₈ = 0 (x₀ is the base layer's equivalent
/// width, area / f(R)), and the ratios x_{i+1}/x_i below which a point is inside at once.
#[derive(Debug)]
struct Ziggurat {
    edge: [f64; LAYERS + 1],
    ratio: [f64; LAYERS],
}

/// The unnormalised density e^{−x²/2}.
fn density(x: f64) -> f64 {
    libm::exp(-0.5 * x * x)
}

fn ziggurat() -> &'static Ziggurat {
    static TABLES: OnceLock<Ziggurat> = OnceLock::new();
    TABLES.get_or_init(|| {
        let mut edge = [0.0; LAYERS + 1];
        edge[0] = LAYER_AREA / density(TAIL_START);
        edge[1] = TAIL_START;
        for i in 2..LAYERS {
            edge[i] = libm::sqrt(-2.0 * libm::log(LAYER_AREA / edge[i - 1] + density(edge[i - 1])));
        }
        edge[LAYERS] = 0.0;
        let ratio = std::array::from_fn(|i| edge[i + 1] / edge[i]);
        Ziggurat { edge, ratio }
    })
}

/// The high 53 bits of `bits` as a number in (0, 1). Through i64, which x86-64 converts
/// in one instruction (u64 takes a branch); the same value, as the bits fit in 53.
#[inline]
fn unit_interval(bits: u64) -> f64 {
    (((bits >> 11) as i64) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

impl Rng {
    pub fn new(seed: u64) -> Rng {
        let mut x = seed;
        Rng { s: [splitmix(&mut x), splitmix(&mut x), splitmix(&mut x), splitmix(&mut x)], tables: ziggurat() }
    }

    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        unit_interval(self.next_u64())
    }

    /// Standard normal. One 64-bit draw gives the layer (the low 7 bits) and a uniform in
    /// (−1, 1) (the high 53); 98.8 % of samples return after one comparison, here, inline;
    /// the rest continue out of line.
    #[inline]
    pub fn gaussian(&mut self) -> f64 {
        let (layer, u) = self.layer_and_uniform();
        if u.abs() < self.tables.ratio[layer] {
            return u * self.tables.edge[layer];
        }
        self.gaussian_outside_the_core(layer, u)
    }

    #[inline]
    fn layer_and_uniform(&mut self) -> (usize, f64) {
        let bits = self.next_u64();
        ((bits as usize) & (LAYERS - 1), 2.0 * unit_interval(bits) - 1.0)
    }

    /// The rest of [`Rng::gaussian`] for a draw outside its layer's core: the tail, the
    /// wedge between the layer's inner and outer edge, or a rejection and a new draw.
    #[cold]
    #[inline(never)]
    fn gaussian_outside_the_core(&mut self, mut layer: usize, mut u: f64) -> f64 {
        let z = self.tables;
        loop {
            if layer == 0 {
                return self.gaussian_tail(u < 0.0);
            }
            // Between the layer's inner and outer edge: accept under the density.
            let x = u * z.edge[layer];
            let outer = density(z.edge[layer]);
            let inner = density(z.edge[layer + 1]);
            if outer + self.uniform() * (inner - outer) < density(x) {
                return x;
            }
            (layer, u) = self.layer_and_uniform();
            if u.abs() < z.ratio[layer] {
                return u * z.edge[layer];
            }
        }
    }

    /// A sample beyond R (Marsaglia's tail method).
    fn gaussian_tail(&mut self, negative: bool) -> f64 {
        loop {
            let x = libm::log(self.uniform()) / TAIL_START;
            let y = libm::log(self.uniform());
            if -2.0 * y >= x * x {
                return if negative { x - TAIL_START } else { TAIL_START - x };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_seed_gives_the_same_sequence() {
        let (mut a, mut b) = (Rng::new(7), Rng::new(7));
        for _ in 0..100 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
        assert_ne!(Rng::new(7).next_u64(), Rng::new(8).next_u64());
    }

    #[test]
    fn the_ziggurat_tables_are_a_ziggurat() {
        let z = ziggurat();
        assert!(z.edge.windows(2).all(|w| w[0] > w[1]), "edges not decreasing: {:?}", z.edge);
        assert!(z.edge[LAYERS - 1] > 0.0 && z.edge.iter().all(|x| x.is_finite()));
        // Every layer above the base has the same area.
        for i in 1..LAYERS {
            let area = z.edge[i] * (density(z.edge[i + 1]) - density(z.edge[i]));
            assert!((area - LAYER_AREA).abs() < 1e-9, "layer {i}: {area}");
        }
    }

    /// Φ by the complementary error function.
    fn normal_cdf(x: f64) -> f64 {
        0.5 * libm::erfc(-x / std::f64::consts::SQRT_2)
    }

    #[test]
    fn gaussian_samples_follow_the_normal_distribution() {
        let mut r = Rng::new(5);
        let n = 400_000;
        let mut xs: Vec<f64> = (0..n).map(|_| r.gaussian()).collect();
        xs.sort_by(f64::total_cmp);
        // Kolmogorov–Smirnov: the critical value at the 0.1 % level is 1.95/√n.
        let ks = xs
            .iter()
            .enumerate()
            .map(|(i, &x)| {
                let f = normal_cdf(x);
                (f - i as f64 / n as f64).abs().max(((i + 1) as f64 / n as f64 - f).abs())
            })
            .fold(0.0, f64::max);
        assert!(ks < 1.95 / (n as f64).sqrt(), "KS statistic {ks}");
        // The tails beyond the base layer come from their own branch: their share must be
        // 2(1 − Φ(R)) within five standard deviations of the count.
        let expected = 2.0 * (1.0 - normal_cdf(TAIL_START)) * n as f64;
        let tails = xs.iter().filter(|x| x.abs() > TAIL_START).count() as f64;
        assert!((tails - expected).abs() < 5.0 * expected.sqrt(), "{tails} beyond R, expected {expected:.0}");
        assert!(xs.iter().all(|x| x.is_finite()));
    }

    #[test]
    fn gaussian_moments() {
        let mut r = Rng::new(1);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| r.gaussian()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.01 && (var - 1.0).abs() < 0.01, "mean {mean}, variance {var}");
    }
}
