//! hyflight-flight: conceptual sizing, standard atmosphere, drag, the engine interface, the
//! equations of motion with their RK4 integrator, the Goddard throttle law and the flight loop of
//! a vertical hybrid sounding rocket (docs/model.md §7–10).
//!
//! Pure models (state in, result out): `sizing`, `atmosphere`, `drag`, `control`, `engine`,
//! `rasp`, `eom`, `integrator`; the loop `flight`, its `events`, its `record` and the
//! post-processing `summary` are separate modules. `cases` holds the paper's Appendix A case and
//! `calibrate` the one-off drag-scale fit.
//!
//! ## Reference
//! The paper (docs/model.md for its description) §IV, §V.B–D and Appendix A.

pub mod atmosphere;
pub mod calibrate;
pub mod cases;
pub mod control;
pub mod drag;
pub mod engine;
pub mod eom;
mod error;
pub mod events;
pub mod flight;
pub mod gravity;
pub mod hybrid;
pub mod hybrid_flight;
pub mod integrator;
pub mod n2o_engine;
pub mod planar;
pub mod rasp;
pub mod record;
pub mod share;
pub mod sizing;
pub mod summary;

pub use error::{BoxedEngineError, FlightError, FlightResult};
