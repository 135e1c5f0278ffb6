//! `hyflight`: the command line of the hybrid-rocket propulsion and flight simulator.
//!
//! Every subcommand lives in its own module (`cmd_*.rs`), which parses its arguments, calls the
//! library, writes the files, draws the figures (`plot.rs`) and prints; models, report text and
//! figure data live in the library crates (`hyflight_sim::report`). No `cmd_*` module uses another.
//!
//! ```text
//! hyflight paper --out results/paper          # the paper's campaign: Table 1, shares, Appendix A
//! hyflight simulate cases/planar_small.toml --out /tmp/p   # one case file: summary, trajectory, plot
//! hyflight --help                             # every subcommand
//! ```
//!
//! (A binary has no doc tests; the library calls behind these commands are doc-tested on
//! `hyflight-sim`'s front page.)

/// `println!` that returns an error (a full disk) instead of panicking: `outln!(...)?`.
#[macro_export]
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)
            .map_err(|e| $crate::CliError::io("standard output", e))
    }};
}

/// `print!` that returns an error instead of panicking: `out!(...)?`.
#[macro_export]
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout().lock(), $($arg)*)
            .map_err(|e| $crate::CliError::io("standard output", e))
    }};
}

mod cmd_dispersion;
mod cmd_flight;
mod cmd_identify;
mod cmd_motor;
mod cmd_n2o;
mod cmd_paper;
mod cmd_rocket;
mod error;
mod plot;
mod units;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

pub use error::{CliError, CliResult};

#[derive(Parser)]
#[command(
    name = "hyflight",
    version,
    about = "Hybrid-rocket propulsion and sounding-rocket flight simulation",
    long_about = "hyflight couples chemical equilibrium (NASA CEA method), a hybrid motor model \
                  and a vertical flight with an optimal throttle law."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Rocket performance of a propellant pair (chamber, throat, exit), like NASA CEA's rocket problem
    Rocket(Box<cmd_rocket::Args>),
    /// Conceptual sizing of a hybrid sounding rocket (docs/model.md §7)
    Design(cmd_flight::DesignArgs),
    /// Standard atmosphere at the given geometric altitudes (m), as CSV
    Atmosphere(cmd_flight::AtmosphereArgs),
    /// Fly one case file (TOML) and write its trajectory, summary and plots
    Simulate(cmd_flight::SimulateArgs),
    /// Ground firing of a hybrid motor given by a case file (TOML)
    Motor(cmd_motor::Args),
    /// Reproduce the paper's whole campaign (36 flights, Appendix A, Isp shares)
    Paper(cmd_paper::Args),
    /// Fit case parameters to facts (Levenberg-Marquardt) and predict held-out facts
    Identify(cmd_identify::Args),
    /// Check the N2O motor against real firings (K240H, Halcyon, Defiance)
    Validate(cmd_n2o::ValidateArgs),
    /// Monte Carlo dispersion of a plan: rockets designed on the nominal model, flown on sampled true motors
    Dispersion(cmd_dispersion::Args),
    /// Merge the shards of a dispersion (`dispersion --shard I/N`) into one run
    Merge(cmd_dispersion::MergeArgs),
}

/// mimalloc instead of the system allocator: it keeps freed memory for reuse and maps its
/// arenas with transparent huge pages where the kernel allows them, so the large buffers of a
/// run (the flight record, the figure's pixels, the table's text) cost a few hundred page faults
/// instead of about 4 400 (`hyflight simulate cases/appendix_a.toml`; docs/speed.md).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Transparent huge pages off for this process, for the long runs that fly many flights on
/// every thread (`paper`, `dispersion`, `identify`). mimalloc maps its arenas with huge pages
/// where the kernel allows them: a short run (`simulate`) then touches its fresh memory in a few
/// hundred faults instead of thousands, but a long run that frees and reuses memory on two
/// threads has huge pages zeroed again and again (`hyflight paper`: 1.4–2.1 s of system time
/// instead of 0.6 s, 5.3–5.5 s wall instead of 4.5–4.6 s; docs/speed.md). A kernel without the
/// setting leaves things as they are.
fn no_transparent_huge_pages() {
    #[cfg(target_os = "linux")]
    // SAFETY: PR_SET_THP_DISABLE takes plain integers and touches no memory of ours.
    unsafe {
        libc::prctl(libc::PR_SET_THP_DISABLE, 1, 0, 0, 0);
    }
}

fn main() -> ExitCode {
    // A closed pipe (`hyflight atmosphere ... | head`) ends the process quietly, as Unix tools
    // do, instead of an error at every write.
    #[cfg(unix)]
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    if matches!(
        cli.command,
        Command::Paper(_) | Command::Dispersion(_) | Command::Identify(_)
    ) {
        no_transparent_huge_pages();
    }
    let result = match cli.command {
        Command::Rocket(a) => cmd_rocket::run(*a),
        Command::Design(a) => cmd_flight::run_design(a),
        Command::Atmosphere(a) => cmd_flight::run_atmosphere(a),
        Command::Simulate(a) => cmd_flight::run_simulate(a),
        Command::Motor(a) => cmd_motor::run(a),
        Command::Paper(a) => cmd_paper::run(a),
        Command::Identify(a) => cmd_identify::run(a),
        Command::Validate(a) => cmd_n2o::run_validate(a),
        Command::Dispersion(a) => cmd_dispersion::run(a),
        Command::Merge(a) => cmd_dispersion::run_merge(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // Each cause once: a cause whose text the message already holds is not repeated.
            let mut said = e.to_string();
            let mut text = format!("error: {said}\n");
            let mut source = std::error::Error::source(&e);
            while let Some(s) = source {
                let m = s.to_string();
                if !said.contains(&m) {
                    text.push_str(&format!("  caused by: {m}\n"));
                    said.push_str(&m);
                }
                source = s.source();
            }
            use std::io::Write as _;
            let _ = std::io::stderr().lock().write_all(text.as_bytes());
            ExitCode::FAILURE
        }
    }
}
