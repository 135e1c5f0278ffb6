//! U.S. Standard Atmosphere 1976 from 86 to 1000 km geometric: kinetic temperature T(Z) (K) of
//! the four upper layers, number densities n_i (m⁻³) of N2, O, O2, Ar, He and H from the
//! standard's diffusion and flux equations, p = k Σ n_i T (Pa), ρ = Σ n_i m_i / N_A (kg/m³); Z in m.
//!
//! Temperature (§1.2.5, Eq. 21–32; Z in km): 86–91 isothermal T7 = 186.8673 K; 91–110 elliptical
//! T = Tc + A √(1 − ((Z − 91)/a)²), Tc = 263.1905 K, A = −76.3232 K, a = −19.9429 km; 110–120
//! linear, 12 K/km from 240 K; 120–1000 T = T∞ − (T∞ − T10) exp(−λ ξ), T∞ = 1000 K, T10 = 360 K,
//! λ = 0.01875 /km, ξ = (Z − 120)(r0 + 120)/(r0 + Z). T and dT/dZ are continuous at every
//! boundary to the standard's printed digits (the ellipse ends at 239.99973 K, not 240 K, at 110 km).
//!
//! Number densities (§1.3, Eq. 33–40): for N2, O, O2, Ar, He
//! n_i(Z) = n_i(86 km) (T7/T) exp(−∫_86^Z (f_i + v_i) dZ), with below 115 km
//! f_i = g D_i/((D_i + K) R* T) (M_i + M K/D_i + α_i R* T'/g) and above f_i = g/(R* T)(M_i + α_i R* T'/g)
//! (N2: f = g M/(R* T) everywhere, M = M0 up to 100 km and M(N2) above); D_i = a_i/n_b (T/273.15)^b_i,
//! eddy diffusion K = 120 m²/s to 95 km, K = 120 exp(1 − 400/(400 − (Z − 95)²)) to 115 km, 0 above;
//! v_i the standard's transport terms Q (Z − U)² exp(−W (Z − U)³) (+ q (u − Z)² exp(−w (u − Z)³) for
//! O below 97 km) up to 150 km. Hydrogen from 150 km with the escape flux φ = 7.2e11 m⁻² s⁻¹ and
//! n_H(500 km) = 8e10 m⁻³ (Eq. 39–40), zero below 150 km (the standard's own 1e-5 step in p there).
//!
//! Where the standard leaves a choice, it is read as ussa1976 0.3.4 (Nollet) reads it, so the two
//! can be compared: the background density n_b of D_i is n(N2) for O and O2, n(N2)+n(O)+n(O2) for
//! Ar and He, the sum of those five for H; M in the K term is M(N2) for O.
//!
//! Numerics: the 7 integrals (5 exponents, τ of H and the flux integral of H, turned into forward
//! integrals so that one pass does all) are integrated once (by the `upper_table` example into
//! the embedded `upper_table.bin`, which a test checks against a fresh integration) with classic
//! RK4 on nodes every 100 m from 86 to 150 km and every 1 km to 1000 km (every breakpoint of the
//! model is a node; each interval uses its own piece of every piecewise formula). Between nodes ρ, a and ln n are cubic
//! Hermite interpolants with the exact node slopes (from the same equations): p, ρ and a are
//! continuous (but for the standard's own 1e-5 step at 150 km, where H begins), C¹ inside each
//! interval, and their slopes jump only where the standard's do (M at 100 km). ρ itself, not ln ρ,
//! is interpolated so that the integrator's call is two cubics and no exp (error ~(h/H)⁴/384 with
//! the scale height H ≥ 5 km below 150 km, ≥ 20 km above). Halving both steps changes ρ, n and a by
//! at most 1.4e-9, 1.9e-9 and 1.1e-9 relative (test `upper_grid_is_converged` asserts < 5e-9).
//!
//! Speed of sound: the standard does not define it above 86 km (non-continuum). Here
//! a = √(γ R* T / M(Z)) with γ = 1.4 and the mean molar mass M(Z) = ρ N_A / n: the formula of the
//! lower atmosphere (continuous at 86 km), kept only to give the drag model a Mach number.
//! **Warning:** it is not a physical sound speed above ~100 km (atomic O dominates, γ → 5/3, the
//! mean free path exceeds a vehicle's size), and neither is the continuum drag it feeds.
//!
//! ## Reference
//! - U.S. Standard Atmosphere, 1976, NOAA-S/T 76-1562, §1.2.5 (Eq. 21–32), §1.3 (Eq. 33–40),
//!   Tables 5–7 (constants), p. 13 (number densities at 86 km).
//! - Checked against ussa1976 0.3.4 (PyPI, Y. Nollet), tools/atmosphere/make_upper_reference.py.

/// Boltzmann constant of the 1976 standard, J/K.
pub const BOLTZMANN_J_K: f64 = 1.380_622e-23;
/// Avogadro constant of the 1976 standard, 1/mol.
pub const AVOGADRO_1_MOL: f64 = 6.022_169e23;
/// R* in J/(mol K).
const R_MOL: f64 = 8.314_32;
const G0: f64 = hyflight_numerics::constants::G0_M_S2;
const R0: f64 = super::R0_M;
/// Sea-level molar mass, kg/mol.
const M0: f64 = super::M0_KG_KMOL * 1e-3;

/// Lower and upper bound of this model, m.
pub const Z7_M: f64 = 86_000.0;
pub const Z12_M: f64 = 1_000_000.0;
const Z8: f64 = 91_000.0;
const Z9: f64 = 110_000.0;
const Z10: f64 = 120_000.0;
const Z_H: f64 = 150_000.0;
const Z11: f64 = 500_000.0;
const T7: f64 = 186.867_3;
const T9: f64 = 240.0;
const T10: f64 = 360.0;
const T11: f64 = 999.235_6;
const T_INF: f64 = 1000.0;
const LAMBDA_1_M: f64 = 0.018_75e-3;
const LK9_K_M: f64 = 12.0e-3;
const TC: f64 = 263.190_5;
const A_ELL: f64 = -76.323_2;
const B_ELL_M: f64 = -19_942.9;
const K7_M2_S: f64 = 120.0;
const PHI_H: f64 = 7.2e11;
const H_500: f64 = 8.0e10;

/// Species of the upper atmosphere, in this order.
pub const SPECIES: [&str; 6] = ["N2", "O", "O2", "Ar", "He", "H"];
/// Molar masses, kg/mol (Table 3).
const MOLAR: [f64; 6] = [
    0.028_013_4,
    0.015_999_39,
    0.031_998_8,
    0.039_948,
    0.004_002_6,
    0.001_007_97,
];
/// Number densities at 86 km, m⁻³ (p. 13); H: 0 (starts at 150 km).
const N_86: [f64; 5] = [1.129_794e20, 8.6e16, 3.030_898e19, 1.351_400e18, 7.5817e14];
/// Thermal diffusion factor α_i (Table 6).
const ALPHA: [f64; 6] = [0.0, 0.0, 0.0, 0.0, -0.40, -0.25];
/// Molecular diffusion a_i (m⁻¹ s⁻¹) and b_i (Table 6); N2 unused.
const DIFF_A: [f64; 6] = [0.0, 6.986e20, 4.863e20, 4.487e20, 1.7e21, 3.305e21];
const DIFF_B: [f64; 6] = [0.0, 0.75, 0.75, 0.87, 0.691, 0.5];
/// Transport terms Q (m⁻³), U (m), W (m⁻³) of O, O2, Ar, He (Table 7).
const TRANSPORT: [(f64, f64, f64); 4] = [
    (-5.809_644e-13, 56_903.11, 2.706_240e-14),
    (1.366_212e-13, 86_000.0, 8.333_333e-14),
    (9.434_079e-14, 86_000.0, 8.333_333e-14),
    (-2.457_369e-13, 86_000.0, 6.666_667e-13),
];
/// The second transport term of O below 97 km: q (m⁻³), u (m), w (m⁻³).
const O_HUMP: (f64, f64, f64) = (-3.416_248e-12, 97_000.0, 5.008_765e-13);

/// Default node spacings, m: 86–150 km and 150–1000 km.
pub(crate) const STEP_LOW_M: f64 = 100.0;
pub(crate) const STEP_HIGH_M: f64 = 1_000.0;

/// Gravity of the 1976 standard, m/s².
#[inline(always)]
fn gravity(z: f64) -> f64 {
    let r = R0 / (R0 + z);
    G0 * r * r
}

/// Which layer of the temperature profile (chosen by the interval, not by z, so that a step
/// uses one formula from end to end).
#[derive(Debug, Clone, Copy, PartialEq)]
enum TLayer {
    Iso,
    Ellipse,
    Linear,
    Exp,
}

fn t_layer(zc: f64) -> TLayer {
    if zc <= Z8 {
        TLayer::Iso
    } else if zc <= Z9 {
        TLayer::Ellipse
    } else if zc <= Z10 {
        TLayer::Linear
    } else {
        TLayer::Exp
    }
}

/// Kinetic temperature (K) and dT/dZ (K/m) in a given layer.
#[inline(always)]
fn temperature_in(layer: TLayer, z: f64) -> (f64, f64) {
    match layer {
        TLayer::Iso => (T7, 0.0),
        TLayer::Ellipse => {
            let u = (z - Z8) / B_ELL_M;
            let s = (1.0 - u * u).max(0.0).sqrt();
            (TC + A_ELL * s, -A_ELL * u / (B_ELL_M * s))
        }
        TLayer::Linear => (T9 + LK9_K_M * (z - Z9), LK9_K_M),
        TLayer::Exp => {
            let r = (R0 + Z10) / (R0 + z);
            let e = (-LAMBDA_1_M * (z - Z10) * r).exp();
            (
                T_INF - (T_INF - T10) * e,
                LAMBDA_1_M * (T_INF - T10) * r * r * e,
            )
        }
    }
}

/// Kinetic temperature (K) and dT/dZ (K/m) at geometric altitude `z` (86–1000 km).
#[inline]
pub fn temperature(z: f64) -> (f64, f64) {
    temperature_in(t_layer(z), z)
}

/// The piecewise choices of one integration interval, taken at its midpoint `zc`.
#[derive(Debug, Clone, Copy)]
struct Regime {
    t: TLayer,
    /// M in the N2 equation and in the K term: M0 up to 100 km, M(N2) above.
    m_mean: f64,
    /// Eddy diffusion: None above 115 km, Some(false) constant (< 95 km), Some(true) decaying.
    eddy: Option<bool>,
    /// Transport terms (≤ 150 km) and the O hump (< 97 km).
    transport: bool,
    hump: bool,
    /// Hydrogen present (> 150 km) and its flux integral still running (< 500 km).
    hydrogen: bool,
    flux: bool,
}

impl Regime {
    fn at(zc: f64) -> Self {
        Regime {
            t: t_layer(zc),
            m_mean: if zc <= 100_000.0 { M0 } else { MOLAR[0] },
            eddy: if zc >= 115_000.0 {
                None
            } else {
                Some(zc >= 95_000.0)
            },
            transport: zc <= Z_H,
            hump: zc <= 97_000.0,
            hydrogen: zc >= Z_H,
            flux: zc <= Z11,
        }
    }
}

/// Integration state: exponents I_i of N2, O, O2, Ar, He; σ = ∫_150^Z M_H g/(R* T);
/// J = ∫_150^Z (φ/D_H)(T/T11)^(1+α_H) e^σ.
type State = [f64; 7];

/// Number densities of the five diffusing species from the exponents, m⁻³.
#[inline(always)]
fn densities5(t: f64, y: &State) -> [f64; 5] {
    let mut n = [0.0; 5];
    for i in 0..5 {
        n[i] = N_86[i] * (T7 / t) * (-y[i]).exp();
    }
    n
}

/// dy/dZ at z in regime `r`; also returns the five n_i and T, T'.
fn rhs(r: &Regime, z: f64, y: &State) -> State {
    let (t, dt) = temperature_in(r.t, z);
    let g = gravity(z);
    let n = densities5(t, y);
    let grt = g / (R_MOL * t);
    let mut d = [0.0; 7];
    d[0] = grt * r.m_mean;
    let k_eddy = match r.eddy {
        None => 0.0,
        Some(false) => K7_M2_S,
        Some(true) => {
            let x = z - 95_000.0;
            K7_M2_S * (1.0 - 4e8 / (4e8 - x * x)).exp()
        }
    };
    let nb_o = n[0];
    let nb_ar = n[0] + n[1] + n[2];
    for i in 1..5 {
        let base = MOLAR[i] + ALPHA[i] * R_MOL * dt / g;
        let f = if r.eddy.is_some() {
            let nb = if i <= 2 { nb_o } else { nb_ar };
            let dcoef = DIFF_A[i] / nb * (t / 273.15).powf(DIFF_B[i]);
            let m_k = if i == 1 { MOLAR[0] } else { r.m_mean };
            grt * dcoef / (dcoef + k_eddy) * (base + m_k * k_eddy / dcoef)
        } else {
            grt * base
        };
        let mut v = 0.0;
        if r.transport {
            let (q, u, w) = TRANSPORT[i - 1];
            let x = z - u;
            v = q * x * x * (-w * x * x * x).exp();
            if i == 1 && r.hump {
                let (q2, u2, w2) = O_HUMP;
                let x2 = u2 - z;
                v += q2 * x2 * x2 * (-w2 * x2 * x2 * x2).exp();
            }
        }
        d[i] = f + v;
    }
    if r.hydrogen {
        d[5] = MOLAR[5] * grt;
        if r.flux {
            let nb: f64 = n.iter().sum();
            let dh = DIFF_A[5] / nb * (t / 273.15).powf(DIFF_B[5]);
            d[6] = PHI_H / dh * (t / T11).powf(1.0 + ALPHA[5]) * y[5].exp();
        }
    }
    d
}

/// Cubic in t ∈ [0, 1]: c0 + c1 t + c2 t² + c3 t³.
type Cubic = [f64; 4];

/// The Hermite cubic through (0, f0), (1, f1) with slopes d0, d1 per unit t.
fn hermite(f0: f64, f1: f64, d0: f64, d1: f64) -> Cubic {
    [
        f0,
        d0,
        3.0 * (f1 - f0) - 2.0 * d0 - d1,
        2.0 * (f0 - f1) + d0 + d1,
    ]
}

#[inline(always)]
fn cubic(c: &Cubic, t: f64) -> f64 {
    c[0] + t * (c[1] + t * (c[2] + t * c[3]))
}

#[inline(always)]
fn cubic_slope(c: &Cubic, t: f64) -> f64 {
    c[1] + t * (2.0 * c[2] + 3.0 * t * c[3])
}

/// One node's derived quantities, seen from one interval (the regime decides the H and the slopes).
#[derive(Debug, Clone, Copy)]
struct Node {
    ln_n: f64,
    dln_n: f64,
    ln_rho: f64,
    dln_rho: f64,
    a: f64,
    da: f64,
}

/// Constants of the hydrogen solution: σ(500 km) and J(500 km).
#[derive(Debug, Clone, Copy)]
struct HydrogenEnds {
    sigma_500: f64,
    j_500: f64,
}

/// All six number densities (m⁻³) and their logarithmic Z-derivatives (1/m) at a node.
fn species_at(r: &Regime, z: f64, y: &State, h: &HydrogenEnds) -> ([f64; 6], [f64; 6]) {
    let (t, dt) = temperature_in(r.t, z);
    let d = rhs(r, z, y);
    let n5 = densities5(t, y);
    let mut n = [0.0; 6];
    let mut dln = [0.0; 6];
    for i in 0..5 {
        n[i] = n5[i];
        dln[i] = -dt / t - d[i];
    }
    if r.hydrogen {
        let e = (-h.sigma_500).exp();
        let c = H_500 + e * (h.j_500 - y[6]);
        n[5] = c * (T11 / t).powf(1.0 + ALPHA[5]) * (h.sigma_500 - y[5]).exp();
        dln[5] = -e * d[6] / c - (1.0 + ALPHA[5]) * dt / t - d[5];
    }
    (n, dln)
}

fn node(r: &Regime, z: f64, y: &State, h: &HydrogenEnds) -> Node {
    let (t, dt) = temperature_in(r.t, z);
    let (n, dln) = species_at(r, z, y, h);
    let n_tot: f64 = n.iter().sum();
    let rho_na: f64 = n.iter().zip(MOLAR).map(|(n, m)| n * m).sum();
    let dln_n = n.iter().zip(dln).map(|(n, d)| n * d).sum::<f64>() / n_tot;
    let dln_rho = n
        .iter()
        .zip(dln)
        .zip(MOLAR)
        .map(|((n, d), m)| n * m * d)
        .sum::<f64>()
        / rho_na;
    let molar = rho_na / n_tot;
    let a = (super::GAMMA_AIR * R_MOL * t / molar).sqrt();
    // d ln M/dZ = d ln ρ − d ln n.
    let da = 0.5 * a * (dt / t - (dln_rho - dln_n));
    Node {
        ln_n: n_tot.ln(),
        dln_n,
        ln_rho: (rho_na / AVOGADRO_1_MOL).ln(),
        dln_rho,
        a,
        da,
    }
}

/// One interval between nodes, the integrator's part: ρ and a as cubics in t = (Z − z0)/h, in one
/// cache line.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
struct Lean {
    rho: Cubic,
    a: Cubic,
}

/// One interval between nodes, the rest: ln n as a cubic in t and the step.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Interval {
    inv_h: f64,
    ln_n: Cubic,
}

/// The upper atmosphere, integrated once (see the module docs).
#[derive(Clone, PartialEq)]
pub struct UpperAtmosphere {
    lean: Vec<Lean>,
    intervals: Vec<Interval>,
    /// Intervals per metre below and above 150 km.
    inv_low: f64,
    inv_high: f64,
    n_low: usize,
}

impl std::fmt::Debug for UpperAtmosphere {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "UpperAtmosphere {{ {} intervals, 86-1000 km }}",
            self.intervals.len()
        )
    }
}

/// The full upper-atmosphere state at one altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpperState {
    pub temperature_k: f64,
    pub dt_dz: f64,
    pub number_density_m3: f64,
    pub dln_n_dz: f64,
    pub density_kg_m3: f64,
    pub drho_dz: f64,
    pub speed_of_sound_m_s: f64,
    pub da_dz: f64,
    /// Mean molar mass, kg/kmol.
    pub molar_mass_kg_kmol: f64,
}

impl UpperAtmosphere {
    /// Integrate with node spacings `h_low` (86–150 km) and `h_high` (150–1000 km), m; both must
    /// divide the breakpoints (multiples of 100 m below 150 km and of 1 km above work).
    pub(crate) fn with_steps(h_low: f64, h_high: f64) -> Self {
        let n_low = ((Z_H - Z7_M) / h_low).round() as usize;
        let n_high = ((Z12_M - Z_H) / h_high).round() as usize;
        let zs: Vec<f64> = (0..=n_low)
            .map(|k| Z7_M + k as f64 * h_low)
            .chain((1..=n_high).map(|k| Z_H + k as f64 * h_high))
            .collect();
        // Forward RK4 over all intervals; the state at every node.
        let mut ys: Vec<State> = Vec::with_capacity(zs.len());
        let mut y: State = [0.0; 7];
        ys.push(y);
        for w in zs.windows(2) {
            let (z0, z1) = (w[0], w[1]);
            let h = z1 - z0;
            let r = Regime::at(0.5 * (z0 + z1));
            let k1 = rhs(&r, z0, &y);
            let k2 = rhs(&r, z0 + 0.5 * h, &add(&y, 0.5 * h, &k1));
            let k3 = rhs(&r, z0 + 0.5 * h, &add(&y, 0.5 * h, &k2));
            let k4 = rhs(&r, z1, &add(&y, h, &k3));
            for i in 0..7 {
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            ys.push(y);
        }
        let k500 = n_low + ((Z11 - Z_H) / h_high).round() as usize;
        debug_assert!((zs[k500] - Z11).abs() < 1e-6);
        let ends = HydrogenEnds {
            sigma_500: ys[k500][5],
            j_500: ys[k500][6],
        };
        let (lean, intervals) = zs
            .windows(2)
            .enumerate()
            .map(|(k, w)| {
                let (z0, z1) = (w[0], w[1]);
                let h = z1 - z0;
                let r = Regime::at(0.5 * (z0 + z1));
                let a = node(&r, z0, &ys[k], &ends);
                let b = node(&r, z1, &ys[k + 1], &ends);
                let (rho_a, rho_b) = (a.ln_rho.exp(), b.ln_rho.exp());
                (
                    Lean {
                        rho: hermite(rho_a, rho_b, rho_a * a.dln_rho * h, rho_b * b.dln_rho * h),
                        a: hermite(a.a, b.a, a.da * h, b.da * h),
                    },
                    Interval {
                        inv_h: 1.0 / h,
                        ln_n: hermite(a.ln_n, b.ln_n, a.dln_n * h, b.dln_n * h),
                    },
                )
            })
            .unzip();
        UpperAtmosphere {
            lean,
            intervals,
            inv_low: 1.0 / h_low,
            inv_high: 1.0 / h_high,
            n_low,
        }
    }

    /// The interval holding `z` (clamped to the model's range) and t ∈ [0, 1] in it.
    #[inline(always)]
    fn locate(&self, z: f64) -> (usize, f64) {
        let s = if z < Z_H {
            (z - Z7_M) * self.inv_low
        } else {
            self.n_low as f64 + (z - Z_H) * self.inv_high
        };
        let last = self.lean.len() - 1;
        let s = s.clamp(0.0, self.lean.len() as f64);
        let k = (s as usize).min(last);
        (k, s - k as f64)
    }

    /// Density (kg/m³) and speed of sound (m/s) at `z` (clamped to 86–1000 km).
    #[inline(always)]
    pub fn density_and_speed_of_sound(&self, z: f64) -> (f64, f64) {
        let (k, t) = self.locate(z);
        let l = &self.lean[k];
        (cubic(&l.rho, t), cubic(&l.a, t))
    }

    /// Everything at `z` (86–1000 km; clamped).
    pub fn state(&self, z: f64) -> UpperState {
        let (k, t) = self.locate(z);
        let (l, iv) = (&self.lean[k], &self.intervals[k]);
        let zc = z.clamp(Z7_M, Z12_M);
        let (temp, dt) = temperature(zc);
        let rho = cubic(&l.rho, t);
        let n = cubic(&iv.ln_n, t).exp();
        UpperState {
            temperature_k: temp,
            dt_dz: dt,
            number_density_m3: n,
            dln_n_dz: cubic_slope(&iv.ln_n, t) * iv.inv_h,
            density_kg_m3: rho,
            drho_dz: cubic_slope(&l.rho, t) * iv.inv_h,
            speed_of_sound_m_s: cubic(&l.a, t),
            da_dz: cubic_slope(&l.a, t) * iv.inv_h,
            molar_mass_kg_kmol: rho * AVOGADRO_1_MOL / n * 1e3,
        }
    }

    /// Number densities of N2, O, O2, Ar, He, H (m⁻³) at a node altitude or between nodes
    /// (recomputed by one RK4 step from the node below; for tests and reports, not the hot path).
    pub fn species_number_densities(&self, z: f64) -> [f64; 6] {
        // Re-integrate to z: cheap enough for reports, exact to the same order as the table.
        let z = z.clamp(Z7_M, Z12_M);
        let h_low = 1.0 / self.inv_low;
        let h_high = 1.0 / self.inv_high;
        let mut y: State = [0.0; 7];
        let mut z0 = Z7_M;
        let mut hydrogen_ends = None;
        // Two passes: σ and J at 500 km are needed for n_H anywhere.
        for pass in 0..2 {
            y = [0.0; 7];
            z0 = Z7_M;
            let target = if pass == 0 { Z11 } else { z };
            while z0 < target - 1e-9 {
                let step = if z0 < Z_H - 1e-9 { h_low } else { h_high };
                let h = step.min(target - z0);
                let r = Regime::at(z0 + 0.5 * h);
                let k1 = rhs(&r, z0, &y);
                let k2 = rhs(&r, z0 + 0.5 * h, &add(&y, 0.5 * h, &k1));
                let k3 = rhs(&r, z0 + 0.5 * h, &add(&y, 0.5 * h, &k2));
                let k4 = rhs(&r, z0 + h, &add(&y, h, &k3));
                for i in 0..7 {
                    y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
                z0 += h;
            }
            if pass == 0 {
                hydrogen_ends = Some(HydrogenEnds {
                    sigma_500: y[5],
                    j_500: y[6],
                });
            }
        }
        let r = Regime::at(if z0 >= Z_H { z0 + 1.0 } else { z0 - 1.0 });
        species_at(&r, z, &y, &hydrogen_ends.expect("first pass ran")).0
    }
}

#[inline(always)]
fn add(y: &State, h: f64, k: &State) -> State {
    let mut o = *y;
    for i in 0..7 {
        o[i] += h * k[i];
    }
    o
}

/// Magic and layout version of [`UpperAtmosphere::to_bytes`].
const TABLE_MAGIC: &[u8; 8] = b"HYFUA76\x01";
/// f64 values per interval in [`UpperAtmosphere::to_bytes`]: ρ cubic, a cubic, 1/h, ln n cubic.
const TABLE_PER_INTERVAL: usize = 13;

/// The default table (what [`UpperAtmosphere::integrated`] computes), written by
/// `cargo run -p hyflight-flight --release --example upper_table -- crates/flight/src/atmosphere/upper_table.bin`
/// and checked against a fresh integration by the test
/// `regress_embedded_table_is_the_integrated_table`. It spares every process the integration
/// (10.8 M instructions, about 1.5 ms: a tenth of a whole `hyflight simulate` of Appendix A).
static EMBEDDED_TABLE: &[u8] = include_bytes!("upper_table.bin");

impl UpperAtmosphere {
    /// The table with the default node spacings, integrated afresh (module docs).
    pub fn integrated() -> Self {
        Self::with_steps(STEP_LOW_M, STEP_HIGH_M)
    }

    /// The table as bytes: magic, the interval count, the intervals below 150 km and both
    /// inverse spacings, then 13 f64 per interval (ρ and a cubics, 1/h, ln n cubic), all little
    /// endian. [`UpperAtmosphere::from_bytes`] reads it back bit for bit.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(40 + 8 * TABLE_PER_INTERVAL * self.lean.len());
        out.extend_from_slice(TABLE_MAGIC);
        out.extend_from_slice(&(self.lean.len() as u64).to_le_bytes());
        out.extend_from_slice(&(self.n_low as u64).to_le_bytes());
        out.extend_from_slice(&self.inv_low.to_le_bytes());
        out.extend_from_slice(&self.inv_high.to_le_bytes());
        for (l, iv) in self.lean.iter().zip(&self.intervals) {
            for v in l.rho.iter().chain(&l.a).chain([&iv.inv_h]).chain(&iv.ln_n) {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
        out
    }

    /// A table written by [`UpperAtmosphere::to_bytes`]; `None` if the bytes are not one (wrong
    /// magic, length or counts, a non-finite value).
    pub fn from_bytes(b: &[u8]) -> Option<Self> {
        let u64_at = |k: usize| -> Option<u64> {
            Some(u64::from_le_bytes(b.get(k..k + 8)?.try_into().ok()?))
        };
        let f64_at = |k: usize| -> Option<f64> { u64_at(k).map(f64::from_bits) };
        if b.get(..8)? != TABLE_MAGIC {
            return None;
        }
        let n = usize::try_from(u64_at(8)?).ok()?;
        let n_low = usize::try_from(u64_at(16)?).ok()?;
        let (inv_low, inv_high) = (f64_at(24)?, f64_at(32)?);
        if n == 0 || n_low >= n || b.len() != 40 + 8 * TABLE_PER_INTERVAL * n {
            return None;
        }
        let mut lean = Vec::with_capacity(n);
        let mut intervals = Vec::with_capacity(n);
        for k in 0..n {
            let base = 40 + 8 * TABLE_PER_INTERVAL * k;
            let mut v = [0.0; TABLE_PER_INTERVAL];
            for (j, x) in v.iter_mut().enumerate() {
                *x = f64_at(base + 8 * j)?;
                if !x.is_finite() {
                    return None;
                }
            }
            lean.push(Lean {
                rho: [v[0], v[1], v[2], v[3]],
                a: [v[4], v[5], v[6], v[7]],
            });
            intervals.push(Interval {
                inv_h: v[8],
                ln_n: [v[9], v[10], v[11], v[12]],
            });
        }
        (inv_low.is_finite() && inv_high.is_finite()).then_some(UpperAtmosphere {
            lean,
            intervals,
            inv_low,
            inv_high,
            n_low,
        })
    }
}

/// The upper atmosphere with the default steps, once per process: the embedded table (integrated
/// afresh only if it could not be read, which the tests rule out).
pub fn shared() -> &'static UpperAtmosphere {
    static UPPER: std::sync::OnceLock<UpperAtmosphere> = std::sync::OnceLock::new();
    UPPER.get_or_init(|| {
        UpperAtmosphere::from_bytes(EMBEDDED_TABLE).unwrap_or_else(UpperAtmosphere::integrated)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The embedded table is what the integration gives: bit for bit where it was written (x86-64
    /// Linux, glibc's libm), to 1e-12 relative elsewhere (another libm's exp/pow may round
    /// differently in the last bit).
    #[test]
    fn regress_embedded_table_is_the_integrated_table() {
        let embedded = UpperAtmosphere::from_bytes(EMBEDDED_TABLE).expect("embedded table reads");
        let fresh = UpperAtmosphere::integrated();
        if cfg!(all(target_arch = "x86_64", target_os = "linux")) {
            assert!(
                embedded.to_bytes() == fresh.to_bytes(),
                "crates/flight/src/atmosphere/upper_table.bin is stale: regenerate it with \
                 `cargo run -p hyflight-flight --release --example upper_table -- \
                 crates/flight/src/atmosphere/upper_table.bin`"
            );
        }
        let (a, b) = (embedded.to_bytes(), fresh.to_bytes());
        assert_eq!(a.len(), b.len());
        assert_eq!(a[..24], b[..24]);
        for (x, y) in a[24..].chunks(8).zip(b[24..].chunks(8)) {
            let x = f64::from_le_bytes(x.try_into().unwrap());
            let y = f64::from_le_bytes(y.try_into().unwrap());
            assert!((x - y).abs() <= 1e-12 * y.abs().max(1e-300), "{x} vs {y}");
        }
        // The bytes round-trip, and anything else is refused.
        assert_eq!(
            UpperAtmosphere::from_bytes(&fresh.to_bytes()),
            Some(fresh.clone())
        );
        assert_eq!(UpperAtmosphere::from_bytes(&a[..a.len() - 8]), None);
        assert_eq!(UpperAtmosphere::from_bytes(b"HYFUA76"), None);
        let mut nan = a.clone();
        nan[40..48].copy_from_slice(&f64::NAN.to_le_bytes());
        assert_eq!(UpperAtmosphere::from_bytes(&nan), None);
    }

    #[test]
    fn upper_grid_is_converged() {
        let a = shared();
        let b = UpperAtmosphere::with_steps(STEP_LOW_M / 2.0, STEP_HIGH_M / 2.0);
        let mut worst = [0.0f64; 3];
        for i in 0..=914 {
            let z = Z7_M + i as f64 * 1000.0 + 37.0;
            let z = z.min(Z12_M);
            let (sa, sb) = (a.state(z), b.state(z));
            let e = (sa.density_kg_m3 / sb.density_kg_m3 - 1.0).abs();
            assert!(e < 5e-9, "rho at {z}: {e:.2e}");
            worst[0] = worst[0].max(e);
            let e = (sa.number_density_m3 / sb.number_density_m3 - 1.0).abs();
            assert!(e < 5e-9, "n at {z}: {e:.2e}");
            worst[1] = worst[1].max(e);
            let e = (sa.speed_of_sound_m_s / sb.speed_of_sound_m_s - 1.0).abs();
            assert!(e < 5e-9, "a at {z}: {e:.2e}");
            worst[2] = worst[2].max(e);
        }
        println!(
            "grid halving: worst relative change in rho, n, a: {:.2e} {:.2e} {:.2e}",
            worst[0], worst[1], worst[2]
        );
    }

    #[test]
    fn temperature_profile_is_c1() {
        // The standard's constants (Tc, A, a to 6-7 digits) leave 2.7e-4 K at 110 km.
        for (zb, tol_t) in [(Z8, 1e-7), (Z9, 3e-4), (Z10, 1e-7)] {
            let (ta, da) = temperature(zb - 1e-6);
            let (tb, db) = temperature(zb + 1e-6);
            assert!((ta - tb).abs() < tol_t, "T at {zb}: {ta} {tb}");
            assert!((da - db).abs() < 1e-6 * 12.0, "dT/dZ at {zb}: {da} {db}");
        }
        // The standard's T at 500 km (T11) and T → T∞.
        assert!((temperature(Z11).0 - T11).abs() < 1e-3);
        assert!((temperature(Z12_M).0 - 1000.0).abs() < 1e-3);
    }

    #[test]
    fn species_sum_to_the_table() {
        let u = shared();
        for z in [90_000.0, 120_000.0, 150_000.0, 300_000.0, 750_000.0] {
            let n: f64 = u.species_number_densities(z).iter().sum();
            let s = u.state(z);
            assert!(
                (n / s.number_density_m3 - 1.0).abs() < 1e-9,
                "{z}: {n} vs {}",
                s.number_density_m3
            );
        }
    }
}
