//! The command line's error type: every library error, plus I/O and input-file errors with the path.

use std::path::PathBuf;

/// Result of a subcommand.
pub type CliResult<T> = Result<T, CliError>;

/// Everything a subcommand can fail with. Library errors carry their own physical context.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error(transparent)]
    Thermo(#[from] hyflight_thermo::ThermoError),
    #[error(transparent)]
    Motor(#[from] hyflight_motor::MotorError),
    #[error(transparent)]
    Flight(#[from] hyflight_flight::FlightError),
    #[error(transparent)]
    Sim(#[from] hyflight_sim::SimError),
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A CSV file could not be read or written.
    #[error("{path}: {source}")]
    Csv { path: PathBuf, source: csv::Error },
    /// A case file is not valid TOML or does not match the expected fields.
    #[error("{path}: {message}")]
    CaseFile { path: PathBuf, message: String },
    /// A command-line or case-file value is invalid.
    #[error("{field}: {message}")]
    Input { field: String, message: String },
    /// A plot could not be drawn.
    #[error("plot {path}: {message}")]
    Plot { path: PathBuf, message: String },
    /// JSON serialization failed.
    #[error("JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// Some cases of a batch failed; the others were written.
    #[error("{failed} of {total} cases failed (see the messages above and the output files)")]
    CasesFailed { failed: usize, total: usize },
}

impl CliError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        CliError::Io {
            path: path.into(),
            source,
        }
    }

    /// An invalid input value.
    pub fn input(field: impl Into<String>, message: impl Into<String>) -> Self {
        CliError::Input {
            field: field.into(),
            message: message.into(),
        }
    }
}
