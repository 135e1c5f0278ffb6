//! The paper's numbers, in one table: what `hyflight paper`'s report puts beside its own results
//! and what the `val_paper_*` tests assert against. Values are SI (m, s, fractions); `printed` is
//! the text as the paper gives it.
//!
//! §VI prints "233 kg: 223.8 s (O/F 1.9) and 213.8 km (O/F 1.8); 700 kg: 219.0 s and 155.1 km".
//! The scales are swapped there: 5.18 s / (219.0 − 5.18) s = 2.42 % is exactly the Isp gain the
//! paper gives for 233 kg (with 223.8 s it would be 2.37 %), and only the swapped values grow
//! with scale as every other result does. The table holds the corrected reading (233 kg = 219.0 s
//! and 155.1 km, 700 kg = 223.8 s and 213.8 km); docs/model.md §13 gives the arithmetic.
//!
//! ## Reference
//! The paper §IV.B, §VI, Appendix A; docs/model.md §13.

/// A reference value: one number or a range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ref {
    Value(f64),
    Range(f64, f64),
}

/// One number of the paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperNumber {
    /// Stable key, e.g. `m2100.of1.9.controlled.apogee_m`.
    pub key: &'static str,
    /// What it is.
    pub what: &'static str,
    /// SI value (or range).
    pub value: Ref,
    /// As the paper prints it.
    pub printed: &'static str,
    /// Where in the paper.
    pub source: &'static str,
}

use Ref::{Range, Value};

macro_rules! n {
    ($key:expr, $what:expr, $value:expr, $printed:expr, $source:expr) => {
        PaperNumber {
            key: $key,
            what: $what,
            value: $value,
            printed: $printed,
            source: $source,
        }
    };
}

/// Every number of the paper hyflight compares with.
pub const PAPER_NUMBERS: &[PaperNumber] = &[
    // Appendix A
    n!(
        "appendix_a.law_a.apogee_m",
        "Appendix A law (a) apogee",
        Value(310_100.0),
        "310.1 km",
        "App. A"
    ),
    n!(
        "appendix_a.law_b.apogee_m",
        "Appendix A law (b) apogee",
        Value(339_700.0),
        "339.7 km",
        "App. A"
    ),
    n!(
        "appendix_a.law_a.surface_reached_s",
        "Appendix A law (a) reaches the singular surface",
        Value(7.75),
        "7.75 s",
        "App. A"
    ),
    n!(
        "appendix_a.law_b.on_surface_from_s",
        "Appendix A law (b) on the singular surface from",
        Value(13.88),
        "13.88 s",
        "App. A"
    ),
    // Sizing
    n!(
        "sizing.aspect_ratio",
        "aspect ratios of the campaign's rockets",
        Range(6.2, 9.1),
        "6.2–9.1",
        "§IV.B"
    ),
    n!(
        "sizing.aspect_ratio_sg8",
        "largest aspect ratio of the 2100 kg rocket at O/F 2.0, sized at Sg = 8 (Fig. 6)",
        Value(7.73),
        "7.73",
        "§IV.B, Fig. 6"
    ),
    n!(
        "sizing.m2100.diameter_m",
        "diameter of the 2100 kg rocket",
        Value(0.656),
        "656 mm",
        "App. A"
    ),
    // Campaign-wide
    n!(
        "gain.isp",
        "Isp gain of control over all cases",
        Range(0.0195, 0.0244),
        "+1.95 to +2.44 %",
        "§VI"
    ),
    n!(
        "gain.apogee",
        "apogee gain of control over all cases",
        Range(0.0421, 0.0810),
        "+4.21 to +8.10 %",
        "§VI"
    ),
    n!(
        "best_isp_of",
        "best-Isp O/F (233 / 700 / 2100 kg)",
        Value(1.9),
        "1.9 / 1.9 / 1.9",
        "§VI"
    ),
    n!(
        "m233.best_apogee_of",
        "best-apogee O/F, 233 kg",
        Value(1.8),
        "1.8",
        "§VI"
    ),
    n!(
        "m700.best_apogee_of",
        "best-apogee O/F, 700 kg",
        Value(1.8),
        "1.8",
        "§VI"
    ),
    n!(
        "m2100.best_apogee_of",
        "best-apogee O/F, 2100 kg",
        Value(1.9),
        "1.9",
        "§VI"
    ),
    // 2100 kg, O/F 1.9
    n!(
        "m2100.of1.9.controlled.apogee_m",
        "apogee, controlled",
        Value(254_900.0),
        "254.9 km",
        "§VI, Fig. 9"
    ),
    n!(
        "m2100.of1.9.controlled.isp_avg_s",
        "averaged Isp, controlled",
        Value(226.8),
        "226.8 s",
        "§VI, Fig. 9"
    ),
    n!(
        "m2100.of1.9.uncontrolled.constant_swirl",
        "constant Sg, uncontrolled",
        Value(3.69),
        "3.69",
        "§V.A"
    ),
    n!(
        "m2100.of1.9.controlled.swirl_range",
        "Sg range, controlled",
        Range(0.58, 7.31),
        "0.58–7.31",
        "§VI, Fig. 10"
    ),
    n!(
        "m2100.of1.9.uncontrolled.of_range",
        "O/F range, uncontrolled",
        Range(1.22, 2.33),
        "1.22–2.33",
        "§VI, Fig. 10"
    ),
    n!(
        "m2100.of1.9.controlled.throttle_min",
        "deepest throttle, controlled",
        Value(0.184),
        "18.4 %",
        "§VI, Fig. 11"
    ),
    n!(
        "m2100.of1.9.uncontrolled.throttle_min",
        "deepest throttle, uncontrolled",
        Value(0.152),
        "15.2 %",
        "§VI, Fig. 11"
    ),
    n!(
        "m2100.of1.9.controlled.surface_reached_s",
        "reaches the singular surface, controlled",
        Value(7.06),
        "7.06 s",
        "§VI, Fig. 11"
    ),
    n!(
        "m2100.of1.9.controlled.singular_arc_start_s",
        "last singular arc from, controlled",
        Value(19.41),
        "19.41 s",
        "§VI, Fig. 11"
    ),
    n!(
        "m2100.of1.9.controlled.cstar_eff_weighted",
        "weighted η_c*, controlled",
        Value(0.859),
        "85.9 %",
        "§VI"
    ),
    n!(
        "m2100.of1.9.uncontrolled.cstar_eff_weighted",
        "weighted η_c*, uncontrolled",
        Value(0.855),
        "85.5 %",
        "§VI"
    ),
    n!(
        "m2100.of1.9.controlled.throat_growth_weighted",
        "weighted throat growth, controlled",
        Value(0.0372),
        "3.72 %",
        "§VI"
    ),
    n!(
        "m2100.of1.9.uncontrolled.throat_growth_weighted",
        "weighted throat growth, uncontrolled",
        Value(0.0406),
        "4.06 %",
        "§VI"
    ),
    // Scales
    n!(
        "m2100.controlled.throat_growth_final",
        "throat-area growth, controlled, 2100 kg",
        Range(0.0523, 0.0888),
        "5.23–8.88 %",
        "§VI, Fig. 12"
    ),
    n!(
        "m233.controlled.throat_growth_final",
        "throat-area growth, controlled, 233 kg",
        Range(0.197, 0.326),
        "19.7–32.6 %",
        "§VI, Fig. 12"
    ),
    n!(
        "m233.of1.9.controlled.isp_avg_s",
        "233 kg controlled: Isp at O/F 1.9 (the corrected reading)",
        Value(219.0),
        "219.0 s (printed under 700 kg)",
        "§VI"
    ),
    n!(
        "m233.of1.8.controlled.apogee_m",
        "233 kg controlled: apogee at O/F 1.8 (the corrected reading)",
        Value(155_100.0),
        "155.1 km (printed under 700 kg)",
        "§VI"
    ),
    n!(
        "m700.of1.9.controlled.isp_avg_s",
        "700 kg controlled: Isp at O/F 1.9 (the corrected reading)",
        Value(223.8),
        "223.8 s (printed under 233 kg)",
        "§VI"
    ),
    n!(
        "m700.of1.8.controlled.apogee_m",
        "700 kg controlled: apogee at O/F 1.8 (the corrected reading)",
        Value(213_800.0),
        "213.8 km (printed under 233 kg)",
        "§VI"
    ),
    // Shares (Fig. 13), per scale at O/F 1.9
    n!(
        "m233.share.ideal_isp_gain",
        "ideal-Isp gain of control, 233 kg",
        Value(0.0138),
        "1.38 %",
        "§VI.C"
    ),
    n!(
        "m700.share.ideal_isp_gain",
        "ideal-Isp gain of control, 700 kg",
        Value(0.0134),
        "1.34 %",
        "§VI.C"
    ),
    n!(
        "m2100.share.ideal_isp_gain",
        "ideal-Isp gain of control, 2100 kg",
        Value(0.0130),
        "1.30 %",
        "§VI.C"
    ),
    n!(
        "m233.share.total_gain_s",
        "total Isp gain, 233 kg",
        Value(5.18),
        "5.18 s",
        "§VI.C"
    ),
    n!(
        "m700.share.total_gain_s",
        "total Isp gain, 700 kg",
        Value(4.78),
        "4.78 s",
        "§VI.C"
    ),
    n!(
        "m2100.share.total_gain_s",
        "total Isp gain, 2100 kg",
        Value(4.54),
        "4.54 s",
        "§VI.C"
    ),
    n!(
        "m233.share.ideal_gain_s",
        "gain from ideal Isp, 233 kg",
        Value(3.62),
        "3.62 s",
        "§VI.C"
    ),
    n!(
        "m700.share.ideal_gain_s",
        "gain from ideal Isp, 700 kg",
        Value(3.57),
        "3.57 s",
        "§VI.C"
    ),
    n!(
        "m2100.share.ideal_gain_s",
        "gain from ideal Isp, 2100 kg",
        Value(3.49),
        "3.49 s",
        "§VI.C"
    ),
    n!(
        "m233.share.cstar_gain_s",
        "gain from c* efficiency, 233 kg",
        Value(1.25),
        "1.25 s",
        "§VI.C"
    ),
    n!(
        "m700.share.cstar_gain_s",
        "gain from c* efficiency, 700 kg",
        Value(1.09),
        "1.09 s",
        "§VI.C"
    ),
    n!(
        "m2100.share.cstar_gain_s",
        "gain from c* efficiency, 2100 kg",
        Value(0.990),
        "0.990 s",
        "§VI.C"
    ),
    n!(
        "m233.share.erosion_gain_s",
        "gain from throat erosion, 233 kg",
        Value(0.298),
        "0.298 s",
        "§VI.C"
    ),
    n!(
        "m700.share.erosion_gain_s",
        "gain from throat erosion, 700 kg",
        Value(0.121),
        "0.121 s",
        "§VI.C"
    ),
    n!(
        "m2100.share.erosion_gain_s",
        "gain from throat erosion, 2100 kg",
        Value(0.0551),
        "0.0551 s",
        "§VI.C"
    ),
    n!(
        "share.cstar_loss.controlled",
        "Isp loss from c* efficiency, controlled",
        Range(0.161, 0.164),
        "16.1–16.4 %",
        "§VI.C"
    ),
    n!(
        "share.cstar_loss.uncontrolled",
        "Isp loss from c* efficiency, uncontrolled",
        Range(0.167, 0.171),
        "16.7–17.1 %",
        "§VI.C"
    ),
    n!(
        "m233.share.erosion_loss.controlled",
        "erosion loss, 233 kg, controlled",
        Value(0.0143),
        "1.43 %",
        "§VI.C"
    ),
    n!(
        "m233.share.erosion_loss.uncontrolled",
        "erosion loss, 233 kg, uncontrolled",
        Value(0.0156),
        "1.56 %",
        "§VI.C"
    ),
    n!(
        "m2100.share.erosion_loss.controlled",
        "erosion loss, 2100 kg, controlled",
        Value(0.0039),
        "0.39 %",
        "§VI.C"
    ),
    n!(
        "m2100.share.erosion_loss.uncontrolled",
        "erosion loss, 2100 kg, uncontrolled",
        Value(0.0041),
        "0.41 %",
        "§VI.C"
    ),
    n!(
        "share.eq36_residual_s",
        "|Eq. 36 − flight|",
        Value(0.15),
        "≤ 0.15 s",
        "§VI.C"
    ),
];

/// The entry of `key`. Panics on an unknown key: keys are spelled in code, never read from input.
pub fn number(key: &str) -> &'static PaperNumber {
    PAPER_NUMBERS
        .iter()
        .find(|n| n.key == key)
        .unwrap_or_else(|| panic!("no paper number '{key}' in hyflight_sim::paper::PAPER_NUMBERS"))
}

/// The SI value of `key` (the midpoint of a range).
pub fn value(key: &str) -> f64 {
    match number(key).value {
        Value(v) => v,
        Range(a, b) => 0.5 * (a + b),
    }
}

/// The (low, high) of `key` (a value gives (v, v)).
pub fn range(key: &str) -> (f64, f64) {
    match number(key).value {
        Value(v) => (v, v),
        Range(a, b) => (a, b),
    }
}

/// The printed text of `key`.
pub fn printed(key: &str) -> &'static str {
    number(key).printed
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Keys are unique and every range is ordered.
    #[test]
    fn keys_are_unique_and_ranges_ordered() {
        for (i, a) in PAPER_NUMBERS.iter().enumerate() {
            assert!(
                PAPER_NUMBERS[..i].iter().all(|b| b.key != a.key),
                "duplicate key {}",
                a.key
            );
            if let Range(lo, hi) = a.value {
                assert!(lo < hi, "{}", a.key);
            }
        }
    }

    /// The §VI misprint reading: 5.18 s / (219.0 − 5.18) s is the 2.42 % Isp gain of 233 kg.
    #[test]
    fn val_paper_section_vi_swap_is_the_233_kg_gain() {
        let gain = value("m233.share.total_gain_s");
        let isp = value("m233.of1.9.controlled.isp_avg_s");
        let pct = 100.0 * gain / (isp - gain);
        assert!((pct - 2.42).abs() < 0.005, "{pct}");
        // The printed (unswapped) reading would give 2.37 %.
        let wrong = 100.0 * gain / (value("m700.of1.9.controlled.isp_avg_s") - gain);
        assert!((wrong - 2.37).abs() < 0.005, "{wrong}");
    }
}
