//! Random inputs of a dispersion: a counter-based stream per sample (ChaCha12 keyed by the
//! master seed, stream = sample index), standard normals by the inverse normal CDF, correlated
//! through the Cholesky factor of the correlation matrix (a Gaussian copula), and each
//! parameter's value by its own inverse CDF, truncated by inverse-CDF sampling on [F(min), F(max)].
//!
//! A sample's numbers depend only on (seed, sample index): never on the thread that draws them
//! nor on the shard that runs them.
//!
//! ## Reference
//! Acklam's rational approximation of Φ⁻¹ with one Halley refinement step on erfc (full double
//! precision); Φ through erfc. docs/dispersion.md.

use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha12Rng;

/// The generator of sample `index` under master `seed`: key = the seed's 8 little-endian bytes
/// followed by zeros, stream = the sample index, from word 0.
pub fn sample_rng(seed: u64, index: u64) -> ChaCha12Rng {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    let mut rng = ChaCha12Rng::from_seed(key);
    rng.set_stream(index);
    rng.set_word_pos(0);
    rng
}

/// A uniform number in the open interval (0, 1): 53 random bits, centred in their cell.
pub fn open_uniform(rng: &mut ChaCha12Rng) -> f64 {
    ((rng.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// Standard normal CDF Φ(z).
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / std::f64::consts::SQRT_2)
}

/// Inverse standard normal CDF Φ⁻¹(p), p in (0, 1).
pub fn normal_quantile(p: f64) -> f64 {
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    const P_LOW: f64 = 0.024_25;
    let x = if p < P_LOW {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else if p <= 1.0 - P_LOW {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        let q = (-2.0 * (1.0 - p).ln()).sqrt();
        -(((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    // One Halley step on Φ(x) − p.
    let e = normal_cdf(x) - p;
    let u = e * (2.0 * std::f64::consts::PI).sqrt() * (0.5 * x * x).exp();
    x - u / (1.0 + 0.5 * x * u)
}

/// Lower-triangular L with L Lᵀ = `m` (row-major p×p), or the first pivot that is not positive
/// (the matrix is not positive definite).
pub fn cholesky(m: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, usize> {
    let p = m.len();
    let mut l = vec![vec![0.0; p]; p];
    for i in 0..p {
        for j in 0..=i {
            let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            if i == j {
                let d = m[i][i] - s;
                if d.is_nan() || d <= 1e-12 {
                    return Err(i);
                }
                l[i][i] = d.sqrt();
            } else {
                l[i][j] = (m[i][j] - s) / l[j][j];
            }
        }
    }
    Ok(l)
}

/// The correlated standard normals of sample `index`: z = L n, n iid N(0, 1) drawn in parameter
/// order from the sample's stream. `l` = None: independent.
pub fn sample_normals(seed: u64, index: u64, p: usize, l: Option<&[Vec<f64>]>) -> Vec<f64> {
    let mut rng = sample_rng(seed, index);
    let n: Vec<f64> = (0..p)
        .map(|_| normal_quantile(open_uniform(&mut rng)))
        .collect();
    match l {
        None => n,
        Some(l) => (0..p)
            .map(|i| (0..=i).map(|k| l[i][k] * n[k]).sum())
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Φ⁻¹(Φ(z)) = z to near machine precision over the range a sample reaches.
    #[test]
    fn quantile_inverts_cdf() {
        for i in -80..=80 {
            let z = i as f64 * 0.1;
            let back = normal_quantile(normal_cdf(z));
            // Above the median Φ(z) itself keeps only ~1e-16 absolute: 1 − Φ(6) ≈ 1e-9 has
            // 7 significant digits left, so the round trip is as good as its input there.
            let tol = if z <= 0.0 {
                1e-12
            } else {
                1e-16 / (1.0 - normal_cdf(z))
            };
            assert!((back - z).abs() < tol.max(1e-12) * 10.0, "{z} -> {back}");
        }
        assert!((normal_quantile(0.975) - 1.959_963_984_540_054).abs() < 1e-13);
        assert_eq!(normal_quantile(0.5), 0.0);
    }

    /// A sample's stream depends on (seed, index) only, and streams differ.
    #[test]
    fn streams_are_counter_based() {
        let a = sample_normals(7, 3, 4, None);
        let _ = sample_normals(7, 2, 4, None);
        assert_eq!(a, sample_normals(7, 3, 4, None));
        assert_ne!(a, sample_normals(7, 4, 4, None));
        assert_ne!(a, sample_normals(8, 3, 4, None));
    }

    /// Many samples: mean ≈ 0, sd ≈ 1, and the imposed correlation comes out.
    #[test]
    fn correlated_normals_have_the_asked_moments() {
        let r = 0.6;
        let l = cholesky(&[vec![1.0, r], vec![r, 1.0]]).unwrap();
        let n = 20_000;
        let (mut sx, mut sy, mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for i in 0..n {
            let z = sample_normals(1, i, 2, Some(&l));
            sx += z[0];
            sy += z[1];
            sxx += z[0] * z[0];
            syy += z[1] * z[1];
            sxy += z[0] * z[1];
        }
        let n = n as f64;
        assert!((sx / n).abs() < 0.03 && (sy / n).abs() < 0.03);
        assert!((sxx / n - 1.0).abs() < 0.04 && (syy / n - 1.0).abs() < 0.04);
        assert!((sxy / n - r).abs() < 0.03, "{}", sxy / n);
    }

    #[test]
    fn cholesky_refuses_non_spd() {
        assert!(cholesky(&[vec![1.0, 0.5], vec![0.5, 1.0]]).is_ok());
        assert_eq!(cholesky(&[vec![1.0, 1.2], vec![1.2, 1.0]]), Err(1));
    }
}
