//! Quantities with units on the command line: the library's parser ([`hyflight_sim::units`]).

pub use hyflight_sim::units::{parse_quantity, Dim};
