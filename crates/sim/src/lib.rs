//! hyflight-sim: the library a hyflight user calls — case files and their schema, scenarios,
//! trajectory tables, campaigns, the paper's reference numbers and whole-or-absent output files —
//! over the model crates (`hyflight-thermo`, `hyflight-motor`, `hyflight-flight`). The `hyflight`
//! binary and the Python package are thin shells over it.
//!
//! Fly one of the paper's rockets (sized from its gross mass and O/F, its hybrid motor coupled to
//! the flight at every step) and print its apogee:
//!
//! ```
//! # let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
//! # std::env::set_current_dir(&root).unwrap();
//! use hyflight_sim::Scenario;
//! let s = Scenario::load("cases/paper/m233_of1.9_controlled.toml")?;
//! let f = s.fly()?;
//! println!("{}: apogee {:.1} km", s.name(), f.summary().apogee_m * 1e-3);
//! # assert!(f.summary().apogee_m > 100e3);
//! # Ok::<(), hyflight_sim::SimError>(())
//! ```
//!
//! Change a value by its TOML path and fly again (`with_values`); run the paper's campaign
//! ([`Campaign::paper`]) or a grid of your own ([`Campaign::grid`]); get a trajectory with the
//! motor's channels on every powered row ([`Flight::trajectory`]).
//!
//! ## Reference
//! docs/model.md (the model, section by section, with the paper's equation numbers).

pub mod campaign;
pub mod case;
pub mod dispersion;
pub mod erosion_map;
mod error;
pub mod firing;
pub mod identify;
pub mod launch;
pub mod n2o_case;
pub mod n2o_validation;
pub mod output;
pub mod paper;
pub mod report;
pub mod scenario;
#[doc(hidden)]
pub mod testing;
mod toml_path;
pub mod trajectory;
pub mod units;

pub use campaign::{Campaign, CampaignResult};
pub use error::{error_chain, SimError, SimResult};
pub use identify::{Identification, IdentifyResult};
pub use scenario::{Flight, Flown, Scenario};
pub use trajectory::Trajectory;
