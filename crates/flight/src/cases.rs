//! The paper's Appendix A validation flight: a constant-Isp (260 s) rocket of 656 mm diameter,
//! 2100 kg → 609 kg, 78.5 m/s² at lift-off at full flow, ṁ_min from Eq. 39, flown with law (a) or
//! (b). Masses kg, lengths m, flows kg/s. Used by the tests, the benchmark and the CLI check.
//!
//! ṁ_max = m0 (78.5 + g0) / (260 g0) = 72.73 kg/s; propellant 1491 kg (burn 20.5 s at full flow).
//! The drag (docs/model.md §8 table, a substitute for the paper's model) is scaled by
//! [`APPENDIX_A_K_CD`], fitted once so that law (b) reaches the paper's 339.7 km (see
//! `calibrate::fit_appendix_a_k_cd` and crates/flight/docs/appendix_a_k_cd_fit.md); law (a) is
//! then the independent check against the paper's 310.1 km.
//!
//! ## Reference
//! The paper Appendix A (Eq. 39, Fig. 14) and docs/model.md §10.

use crate::atmosphere::StandardAtmosphere;
use crate::control::ControlLaw;
use crate::drag::{CdTable, DragModel};
use crate::engine::{ConstantIspEngine, MinFlow};
use crate::error::FlightResult;
use crate::flight::{fly, FlightConfig, FlightOutcome, Vehicle};

/// Gross (lift-off) mass, kg.
pub const APPENDIX_A_GROSS_MASS_KG: f64 = 2100.0;
/// Mass at burn-out, kg.
pub const APPENDIX_A_FINAL_MASS_KG: f64 = 609.0;
/// Diameter (drag reference), m.
pub const APPENDIX_A_DIAMETER_M: f64 = 0.656;
/// Constant specific impulse, s.
pub const APPENDIX_A_ISP_S: f64 = 260.0;
/// Net upward acceleration at lift-off at full flow, m/s².
pub const APPENDIX_A_LIFTOFF_ACCELERATION_M_S2: f64 = 78.5;
/// Drag scale fitted so that law (b) reaches 339.7 km (see the module docs).
pub const APPENDIX_A_K_CD: f64 = 0.766_761_919_749;

/// The paper's apogee with law (a), m.
pub const PAPER_APOGEE_LAW_A_M: f64 = 310_100.0;
/// The paper's apogee with law (b), m.
pub const PAPER_APOGEE_LAW_B_M: f64 = 339_700.0;
/// Law (a) reaches the singular surface at 7.75 s (paper).
pub const PAPER_LAW_A_SURFACE_REACHED_S: f64 = 7.75;
/// Law (b) is on the singular surface from 13.88 s to burn-out (paper).
pub const PAPER_LAW_B_ON_SURFACE_FROM_S: f64 = 13.88;

/// Vehicle, engine and settings of the Appendix A flight.
#[derive(Debug, Clone, PartialEq)]
pub struct AppendixA {
    pub vehicle: Vehicle,
    pub engine: ConstantIspEngine,
    pub config: FlightConfig,
}

/// The Appendix A case with throttle law `law` and drag scale `k_cd`.
pub fn appendix_a(law: ControlLaw, k_cd: f64) -> FlightResult<AppendixA> {
    let mdot_max = ConstantIspEngine::max_flow_for_liftoff_acceleration(
        APPENDIX_A_GROSS_MASS_KG,
        APPENDIX_A_LIFTOFF_ACCELERATION_M_S2,
        APPENDIX_A_ISP_S,
    );
    let engine = ConstantIspEngine::new(
        APPENDIX_A_ISP_S,
        mdot_max,
        MinFlow::APPENDIX_A,
        APPENDIX_A_GROSS_MASS_KG - APPENDIX_A_FINAL_MASS_KG,
    )?;
    let drag = DragModel::with_diameter(CdTable::default(), k_cd, APPENDIX_A_DIAMETER_M)?;
    Ok(AppendixA {
        vehicle: Vehicle {
            liftoff_mass_kg: APPENDIX_A_GROSS_MASS_KG,
            drag,
        },
        engine,
        config: FlightConfig {
            law,
            ..FlightConfig::default()
        },
    })
}

/// Fly the Appendix A case (`record`: keep the time series).
pub fn fly_appendix_a(law: ControlLaw, k_cd: f64, record: bool) -> FlightResult<FlightOutcome> {
    let mut case = appendix_a(law, k_cd)?;
    case.config.record = record;
    fly(
        &case.vehicle,
        &mut case.engine,
        &StandardAtmosphere::new(),
        &case.config,
    )
}
