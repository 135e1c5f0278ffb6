//! Guard rail over case files: any value in any numeric field — 0, negatives, NaN, inf,
//! 1e±308, empty strings, numbers with random units — gives either a flight whose every output
//! is finite or an error that names the field's TOML path. Never a panic.

use hyflight_sim::Scenario;
use proptest::prelude::*;

/// The Appendix A case (constant Isp) with `{field}` placeholders, and the TOML path of each.
const CASE: &str = r#"
name = "prop"
[vehicle]
gross_mass = {gross_mass}
final_mass = {final_mass}
diameter = {diameter}
[engine]
type = "constant_isp"
isp = {isp}
liftoff_acceleration = {liftoff_acceleration}
[engine.min_flow]
type = "linear_altitude"
intercept = {intercept}
slope_per_km = {slope_per_km}
ceiling = {ceiling}
[drag]
k_cd = {k_cd}
[throttle]
law = "b"
delta = {delta}
[simulation]
dt = {dt}
max_time = {max_time}
"#;

/// (placeholder, TOML path, a valid value).
const FIELDS: [(&str, &str, &str); 12] = [
    ("gross_mass", "vehicle.gross_mass", "\"2100 kg\""),
    ("final_mass", "vehicle.final_mass", "\"609 kg\""),
    ("diameter", "vehicle.diameter", "\"656 mm\""),
    ("isp", "engine.isp", "\"260 s\""),
    (
        "liftoff_acceleration",
        "engine.liftoff_acceleration",
        "\"78.5 m/s2\"",
    ),
    ("intercept", "engine.min_flow.intercept", "0.4966"),
    ("slope_per_km", "engine.min_flow.slope_per_km", "-3.471e-2"),
    ("ceiling", "engine.min_flow.ceiling", "\"14.31 km\""),
    ("k_cd", "drag.k_cd", "0.766761919749"),
    ("delta", "throttle.delta", "1e-3"),
    ("dt", "simulation.dt", "\"50 ms\""),
    ("max_time", "simulation.max_time", "\"3600 s\""),
];

fn bad_value() -> impl Strategy<Value = String> {
    let numbers = prop_oneof![
        Just(0.0),
        Just(-1.0),
        Just(1e308),
        Just(-1e308),
        Just(1e-308),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        -1e4..1e4f64,
    ];
    let units = prop_oneof![
        Just(""),
        Just(" kg"),
        Just(" s"),
        Just(" m"),
        Just(" km"),
        Just(" bar"),
        Just(" KG"),
        Just(" furlong"),
        Just(" ms"),
        Just(" m/s2"),
    ];
    prop_oneof![
        (numbers.clone(), units).prop_map(|(v, u)| {
            let n = if v.is_nan() {
                "nan".to_string()
            } else if v.is_infinite() {
                if v > 0.0 {
                    "inf".into()
                } else {
                    "-inf".into()
                }
            } else {
                format!("{v:e}")
            };
            if u.is_empty() {
                n
            } else {
                format!("\"{n}{u}\"")
            }
        }),
        Just("\"\"".to_string()),
        Just("\"abc\"".to_string()),
        Just("true".to_string()),
        numbers.prop_map(|v| {
            if v.is_finite() {
                format!("{v:e}")
            } else {
                "nan".into()
            }
        }),
    ]
}

fn case_with(field: usize, value: &str) -> String {
    let mut text = CASE.to_string();
    for (k, (ph, _, good)) in FIELDS.iter().enumerate() {
        let v = if k == field { value } else { good };
        text = text.replace(&format!("{{{ph}}}"), v);
    }
    text
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn any_value_flies_finite_or_names_its_field(field in 0..FIELDS.len(), value in bad_value()) {
        let text = case_with(field, &value);
        let path = FIELDS[field].1;
        let key = path.rsplit('.').next().unwrap();
        match Scenario::from_toml_str(&text, ".") {
            Err(e) => {
                let m = e.to_string();
                prop_assert!(m.contains(path) || m.contains(key), "{path} = {value}: {m}");
            }
            Ok(s) => match s.fly() {
                Ok(f) => {
                    // Every number of every output is finite (the table refuses otherwise).
                    let t = f.trajectory();
                    prop_assert!(t.is_ok(), "{path} = {value}: {:?}", t.err());
                    let j = serde_json::to_string(&f.summary_json(s.case())).unwrap();
                    prop_assert!(!j.contains("NaN") && !j.contains("inf"), "{j}");
                }
                Err(e) => {
                    // A valid-looking case that cannot fly says why (no panic); nothing to check
                    // beyond a message.
                    prop_assert!(!e.to_string().is_empty());
                }
            },
        }
    }
}

/// The unchanged case flies (the guard above is not vacuous).
#[test]
fn the_valid_case_flies() {
    let s = Scenario::from_toml_str(&case_with(usize::MAX, ""), ".").unwrap();
    let f = s.fly().unwrap();
    assert!(f.summary().apogee_m > 300e3);
}
