//! Writes the U.S. 1976 upper-atmosphere table that `hyflight_flight::atmosphere` embeds
//! (`crates/flight/src/atmosphere/upper_table.bin`): the 86–1000 km integration of the standard's
//! diffusion equations (module `atmosphere::upper`), as `UpperAtmosphere::to_bytes` lays it out.
//! The test `regress_embedded_table_is_the_integrated_table` fails when the file is stale.
//!
//! `cargo run -p hyflight-flight --release --example upper_table -- crates/flight/src/atmosphere/upper_table.bin`

use hyflight_flight::atmosphere::upper::UpperAtmosphere;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .ok_or("usage: upper_table OUT.bin (crates/flight/src/atmosphere/upper_table.bin)")?;
    let bytes = UpperAtmosphere::integrated().to_bytes();
    std::fs::write(&path, &bytes)?;
    println!("wrote {path} ({} bytes)", bytes.len());
    Ok(())
}
