//! `[launch]` and `[wind]` of a case file: the planar flight's rail (elevation, length, heading),
//! the Earth's shape and a steady horizontal wind, checked and converted to SI (rad, m, m/s).
//!
//! Without `[launch]` a case flies the paper's vertical 1-D mode.
//!
//! ## Reference
//! docs/model.md §9.1.

use crate::error::{SimError, SimResult};
use crate::units::{Dim, Quantity};
use hyflight_flight::atmosphere::R0_M;
use hyflight_flight::planar::{Earth, Launch};
use serde::Deserialize;

/// `[launch]`
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LaunchSpec {
    /// Rail elevation above the horizon ("85 deg"), in (0, 90] deg.
    pub elevation: Quantity,
    /// Rail length ("12 m"); default 0 (free flight from the pad).
    #[serde(default)]
    pub rail_length: Option<Quantity>,
    /// Launch heading (the downrange direction), from north clockwise; default 0 deg. Only
    /// used with a wind `direction` given as a heading.
    #[serde(default)]
    pub heading: Option<Quantity>,
    /// "flat" (default) or "spherical" (a non-rotating Earth of the 1976 standard's radius).
    #[serde(default)]
    pub earth: Option<String>,
}

/// `[wind]`: a steady horizontal wind.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindSpec {
    /// Wind speed ("5 m/s"), ≥ 0.
    pub speed: Quantity,
    /// "tail" (blowing downrange, default), "head", or the heading the wind blows FROM
    /// ("270 deg"; meteorological convention) — then only its component in the launch plane acts.
    #[serde(default)]
    pub direction: Option<String>,
}

/// The planar launch of a case, or `None` without `[launch]`; `warnings` gets a note when a
/// cross-wind component is dropped.
pub fn launch(
    launch: Option<&LaunchSpec>,
    wind: Option<&WindSpec>,
    warnings: &mut Vec<String>,
) -> SimResult<Option<Launch>> {
    let Some(l) = launch else {
        if wind.is_some() {
            return Err(SimError::input(
                "wind",
                "a wind needs the planar flight: add [launch] (elevation, rail_length)",
            ));
        }
        return Ok(None);
    };
    let elevation = l.elevation.si("launch.elevation", Dim::Angle)?;
    if !(elevation > 0.0 && elevation <= std::f64::consts::FRAC_PI_2 + 1e-12) {
        return Err(SimError::input(
            "launch.elevation",
            format!(
                "{} deg is out of range: must be in (0, 90] deg",
                elevation.to_degrees()
            ),
        ));
    }
    let rail = match &l.rail_length {
        Some(q) => q.si("launch.rail_length", Dim::Length)?,
        None => 0.0,
    };
    if rail.is_nan() || rail < 0.0 {
        return Err(SimError::input(
            "launch.rail_length",
            format!("{rail} m is out of range: must be >= 0"),
        ));
    }
    let heading = match &l.heading {
        Some(q) => q.si("launch.heading", Dim::Angle)?,
        None => 0.0,
    };
    let earth = match l.earth.as_deref() {
        None | Some("flat") => Earth::Flat,
        Some("spherical") => Earth::Spherical { radius_m: R0_M },
        Some(other) => {
            return Err(SimError::input(
                "launch.earth",
                format!("'{other}' is not an Earth model: expected \"flat\" or \"spherical\""),
            ))
        }
    };
    let wind_downrange = match wind {
        None => 0.0,
        Some(w) => {
            let speed = w.speed.si("wind.speed", Dim::Speed)?;
            if speed.is_nan() || speed < 0.0 {
                return Err(SimError::input(
                    "wind.speed",
                    format!("{speed} m/s is out of range: must be >= 0 (give the direction)"),
                ));
            }
            match w.direction.as_deref().map(str::trim) {
                None | Some("tail") => speed,
                Some("head") => -speed,
                Some(text) => {
                    let from = crate::units::parse_quantity("wind.direction", text, Dim::Angle)
                        .map_err(|_| {
                            SimError::input(
                                "wind.direction",
                                format!(
                                    "'{text}' is not a direction: expected \"tail\", \"head\" or \
                                     the heading the wind blows from (\"270 deg\")"
                                ),
                            )
                        })?;
                    // Blowing toward from + 180°: its component along the launch heading.
                    let rel = from - heading;
                    let cross = speed * rel.sin();
                    if cross.abs() > 1e-9 * speed.max(1.0) {
                        warnings.push(format!(
                            "wind: the cross-wind component {:.3} m/s is dropped (planar flight)",
                            cross.abs()
                        ));
                    }
                    -speed * rel.cos()
                }
            }
        }
    };
    Ok(Some(Launch {
        elevation_rad: elevation.min(std::f64::consts::FRAC_PI_2),
        rail_length_m: rail,
        wind_downrange_m_s: wind_downrange,
        earth,
    }))
}
