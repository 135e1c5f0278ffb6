//! Real-fluid properties of the oxidizer feed: nitrous oxide from its Helmholtz-energy equation of
//! state (SI: K, Pa, kg/m³, J/kg, J/(kg K), m/s).
//!
//! - [`n2o`]: the equation of state, single-phase properties at (ρ, T).
//! - [`saturation`]: liquid–vapour equilibrium (equal pressure and Gibbs energy) from the triple
//!   point to the critical point.
//! - [`flash`]: state solvers ρ(p, T), (ρ, u) two-phase aware (the tank), (p, h) and (p, s) (the
//!   injectors).
//!
//! ## Reference
//! E. W. Lemmon, R. Span, "Short Fundamental Equations of State for 20 Industrial Fluids",
//! J. Chem. Eng. Data 51 (2006) 785–850, the nitrous oxide equation; checked
//! against CoolProp's HEOS backend in `tests/n2o_eos.rs` (data: `tests/data/n2o_coolprop.md`).

pub mod flash;
pub mod n2o;
pub mod saturation;

pub use flash::FluidState;
pub use n2o::Props;
pub use saturation::Saturation;
