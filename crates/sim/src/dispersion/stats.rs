//! Statistics of a dispersion's outputs: per case and output the mean, standard deviation and
//! the 5/50/95 % quantiles, each with a 95 % confidence interval; the same for the paired
//! differences between cases (common random numbers: both flew the same sampled plants); and the
//! probability that a rocket leaves more than 5 % of a propellant.
//!
//! Intervals: the mean's is normal (x̄ ± 1.96 s/√n); the standard deviation's is the
//! large-sample one from the sample's fourth moment (distribution-free delta method,
//! Var s² ≈ (m4 − (n−3)/(n−1) s⁴)/n); a quantile's is distribution-free, between the order
//! statistics of ranks ⌊np − 1.96 √(np(1−p))⌋ and ⌈np + 1.96 √(np(1−p))⌉ (normal approximation of
//! the binomial; clamped to [1, n]); a probability's is Wilson's score interval.
//! Quantiles are Hyndman–Fan type 7 (linear between order statistics).

use crate::dispersion::table::{output_index, SampleRow, N_OUT, OUTPUTS};

/// z of a two-sided 95 % interval.
pub const Z95: f64 = 1.959_963_984_540_054;

/// A value with its 95 % confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Estimate {
    pub value: f64,
    pub ci95: [f64; 2],
}

/// The summary of one sample of numbers.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    pub n: usize,
    pub mean: Estimate,
    pub sd: Estimate,
    pub q05: Estimate,
    pub q50: Estimate,
    pub q95: Estimate,
    pub min: f64,
    pub max: f64,
}

/// Type-7 quantile of sorted `x`.
pub fn quantile_sorted(x: &[f64], p: f64) -> f64 {
    let n = x.len();
    if n == 0 {
        return f64::NAN;
    }
    let h = (n - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    x[lo] + (h - lo as f64) * (x[hi] - x[lo])
}

/// Distribution-free 95 % interval of the p-quantile from sorted `x` (order statistics).
pub fn quantile_ci(x: &[f64], p: f64) -> [f64; 2] {
    let n = x.len();
    if n == 0 {
        return [f64::NAN; 2];
    }
    let nf = n as f64;
    let half = Z95 * (nf * p * (1.0 - p)).sqrt();
    let r = ((nf * p - half).floor() as i64).clamp(1, n as i64) as usize;
    let s = ((nf * p + half).ceil() as i64).clamp(1, n as i64) as usize;
    [x[r - 1], x[s - 1]]
}

impl Summary {
    /// Summary of `values` (finite numbers; order does not matter).
    pub fn of(values: &[f64]) -> Summary {
        let n = values.len();
        let mut x = values.to_vec();
        x.sort_by(f64::total_cmp);
        let nf = n as f64;
        let mean = if n > 0 {
            values.iter().sum::<f64>() / nf
        } else {
            f64::NAN
        };
        let (m2, m4) = values.iter().fold((0.0, 0.0), |(a, b), v| {
            let d = v - mean;
            (a + d * d, b + d * d * d * d)
        });
        let var = if n > 1 { m2 / (nf - 1.0) } else { f64::NAN };
        let sd = var.sqrt();
        let m4 = m4 / nf;
        let se_mean = sd / nf.sqrt();
        let se_sd = if n > 3 && sd > 0.0 {
            ((m4 - (nf - 3.0) / (nf - 1.0) * var * var).max(0.0) / nf).sqrt() / (2.0 * sd)
        } else {
            0.0
        };
        let q = |p: f64| Estimate {
            value: quantile_sorted(&x, p),
            ci95: quantile_ci(&x, p),
        };
        Summary {
            n,
            mean: Estimate {
                value: mean,
                ci95: [mean - Z95 * se_mean, mean + Z95 * se_mean],
            },
            sd: Estimate {
                value: sd,
                ci95: [(sd - Z95 * se_sd).max(0.0), sd + Z95 * se_sd],
            },
            q05: q(0.05),
            q50: q(0.50),
            q95: q(0.95),
            min: x.first().copied().unwrap_or(f64::NAN),
            max: x.last().copied().unwrap_or(f64::NAN),
        }
    }

    /// Half-width of the mean's interval relative to |mean|.
    pub fn mean_relative_half_width(&self) -> f64 {
        0.5 * (self.mean.ci95[1] - self.mean.ci95[0]) / self.mean.value.abs()
    }
}

/// Wilson score 95 % interval of a proportion k/n.
pub fn wilson(k: usize, n: usize) -> Estimate {
    if n == 0 {
        return Estimate {
            value: f64::NAN,
            ci95: [f64::NAN; 2],
        };
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = Z95 * Z95;
    let c = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let h = Z95 * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / (1.0 + z2 / n);
    let lo = if k == 0.0 { 0.0 } else { (c - h).max(0.0) };
    let hi = if k == n { 1.0 } else { (c + h).min(1.0) };
    Estimate {
        value: p,
        ci95: [lo, hi],
    }
}

/// The summary of one output.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OutputSummary {
    pub output: String,
    #[serde(flatten)]
    pub summary: Summary,
}

/// One case's statistics.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CaseStats {
    pub case: String,
    /// Samples flown, and those whose flight failed (kept in samples.csv with their message).
    pub samples: usize,
    pub failures: usize,
    /// Output name → summary, in [`OUTPUTS`] order.
    pub outputs: Vec<OutputSummary>,
    /// P(the rocket leaves more than 5 % of its oxidizer or of its fuel load at burn-out).
    pub p_residual_above_5pct: Estimate,
}

/// Paired differences `minus` − `of` over the samples both flew.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PairStats {
    pub case: String,
    pub minus: String,
    pub outputs: Vec<OutputSummary>,
}

/// Statistics of a whole table.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Stats {
    pub cases: Vec<CaseStats>,
    /// Every case minus every earlier case of the plan.
    pub differences: Vec<PairStats>,
}

/// Residual fraction above which a propellant counts as left over.
pub const RESIDUAL_LIMIT: f64 = 0.05;

impl Stats {
    /// Statistics of `rows` (any order) for the `cases` of the plan.
    pub fn compute(rows: &[SampleRow], cases: &[String]) -> Stats {
        let nc = cases.len();
        // Per case: sample → outputs.
        let mut by_case: Vec<std::collections::BTreeMap<u64, Option<[f64; N_OUT]>>> =
            vec![Default::default(); nc];
        for r in rows {
            by_case[r.case].insert(r.sample, r.outputs);
        }
        let ox = output_index("residual_oxidizer_fraction");
        let fu = output_index("residual_fuel_fraction");
        let summaries = |vals: Vec<[f64; N_OUT]>| -> Vec<OutputSummary> {
            OUTPUTS
                .iter()
                .enumerate()
                .map(|(k, name)| {
                    let v: Vec<f64> = vals
                        .iter()
                        .map(|o| o[k])
                        .filter(|v| v.is_finite())
                        .collect();
                    OutputSummary {
                        output: name.to_string(),
                        summary: Summary::of(&v),
                    }
                })
                .collect()
        };
        let case_stats = (0..nc)
            .map(|c| {
                let ok: Vec<[f64; N_OUT]> = by_case[c].values().flatten().copied().collect();
                let above = ok
                    .iter()
                    .filter(|o| o[ox].max(o[fu]) > RESIDUAL_LIMIT)
                    .count();
                CaseStats {
                    case: cases[c].clone(),
                    samples: by_case[c].len(),
                    failures: by_case[c].values().filter(|o| o.is_none()).count(),
                    p_residual_above_5pct: wilson(above, ok.len()),
                    outputs: summaries(ok),
                }
            })
            .collect();
        let mut differences = Vec::new();
        for b in 1..nc {
            for a in 0..b {
                let d: Vec<[f64; N_OUT]> = by_case[b]
                    .iter()
                    .filter_map(|(s, ob)| {
                        let oa = by_case[a].get(s).copied().flatten()?;
                        let ob = (*ob)?;
                        let mut d = [0.0; N_OUT];
                        for k in 0..N_OUT {
                            d[k] = ob[k] - oa[k];
                        }
                        Some(d)
                    })
                    .collect();
                differences.push(PairStats {
                    case: cases[b].clone(),
                    minus: cases[a].clone(),
                    outputs: summaries(d),
                });
            }
        }
        Stats {
            cases: case_stats,
            differences,
        }
    }

    /// The summary of `output` for case `c`.
    pub fn get(&self, c: usize, output: &str) -> &Summary {
        &self.cases[c].outputs[output_index(output)].summary
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Type-7 quantiles of 1..=5 and order-statistic intervals that bracket them.
    #[test]
    fn quantiles_and_their_intervals() {
        let x: Vec<f64> = (1..=5).map(f64::from).collect();
        assert_eq!(quantile_sorted(&x, 0.5), 3.0);
        assert_eq!(quantile_sorted(&x, 0.05), 1.2);
        let y: Vec<f64> = (1..=1000).map(f64::from).collect();
        let ci = quantile_ci(&y, 0.5);
        // np = 500, 1.96 √250 = 31.0: ranks 469 and 531.
        assert_eq!(ci, [469.0, 531.0]);
        let s = Summary::of(&y);
        assert!(s.q05.ci95[0] <= s.q05.value && s.q05.value <= s.q05.ci95[1]);
        assert!((s.mean.value - 500.5).abs() < 1e-12);
        let se = s.sd.value / 1000f64.sqrt();
        assert!((s.mean.ci95[1] - 500.5 - Z95 * se).abs() < 1e-9);
    }

    /// Wilson's interval of 0/100 starts at 0 and is not empty.
    #[test]
    fn wilson_interval() {
        let e = wilson(0, 100);
        assert_eq!(e.value, 0.0);
        assert_eq!(e.ci95[0], 0.0);
        assert!(e.ci95[1] > 0.03 && e.ci95[1] < 0.04, "{:?}", e.ci95);
    }
}
