//! Errors of the thermochemistry crate, with the physical context of the failure.
//!
//! Every variant says what failed, where (species, problem, state) and, for range checks, the
//! bound that was violated, so that a caller can print it as is.

/// Everything that can go wrong in `hyflight-thermo`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ThermoError {
    /// A physical input outside its valid range.
    #[error("{field} = {} is out of range: {bound}", fmt_num(*value))]
    OutOfRange {
        /// The input's name (e.g. `"of"`, `"pc_pa"`, `"area_ratio"`).
        field: &'static str,
        /// The value given.
        value: f64,
        /// The bound that failed, in words (e.g. `"must be > 0"`).
        bound: String,
    },
    /// A species name that is not in the database.
    #[error("unknown species '{name}'{}", did_you_mean_text(did_you_mean))]
    UnknownSpecies {
        /// The name asked for.
        name: String,
        /// The closest names in the database (by edit distance), best first.
        did_you_mean: Vec<String>,
    },
    /// A temperature outside the range covered by a species' thermodynamic data.
    #[error(
        "{field}: T = {} K is outside the data range of '{species}' ({t_min_k}–{t_max_k} K)",
        fmt_num(*t_k)
    )]
    TemperatureOutOfRange {
        /// The input that carried the temperature (e.g. `"fuel temperature"`).
        field: String,
        /// The species whose data does not cover `t_k`.
        species: String,
        /// The temperature asked for (K).
        t_k: f64,
        /// Lower end of the data (K).
        t_min_k: f64,
        /// Upper end of the data (K).
        t_max_k: f64,
    },
    /// A malformed record in thermo.inp or trans.inp.
    #[error("{file} line {line}: {message}")]
    Parse {
        /// Which file (`"thermo.inp"` or `"trans.inp"`).
        file: &'static str,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The product set cannot represent the reactants (an element without any product species),
    /// or a named product has an element the reactants do not have.
    #[error("product set: {0}")]
    Products(String),
    /// The Newton iteration of the Gibbs minimization did not converge.
    #[error(
        "{problem} equilibrium did not converge after {iterations} iterations \
         (O/F = {}, T = {t_k:.1} K, p = {p_pa:.6e} Pa)",
        fmt_num(*of)
    )]
    NotConverged {
        /// `"TP"`, `"HP"`, `"SP"`, `"throat"`, `"exit"`, ...
        problem: &'static str,
        /// Mixture ratio of the solve.
        of: f64,
        /// Last temperature iterate (K).
        t_k: f64,
        /// Pressure (Pa) of the last iterate.
        p_pa: f64,
        /// Iterations done.
        iterations: usize,
    },
    /// A user reactant's formula that cannot be read or used.
    #[error("formula '{formula}' {message}")]
    Formula {
        /// The formula as given.
        formula: String,
        /// What is wrong.
        message: String,
    },
    /// An input value that is not a number, has a wrong unit, or is missing.
    #[error("{field}: {message}")]
    Input {
        /// The input's name (a batch column or a library field).
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A nozzle station whose temperature falls outside the product species' data (frozen and
    /// shifting alike: neither extrapolates the polynomials below their range).
    #[error(
        "{station}: T = {t_k:.1} K is below the product data range (≥ {t_min_k} K); \
         the expansion goes beyond where the thermodynamic data is valid"
    )]
    BelowDataRange {
        /// `"throat"`, `"exit 1"`, ...
        station: String,
        /// The station's temperature (K).
        t_k: f64,
        /// Lowest temperature of the gas data (K).
        t_min_k: f64,
    },
    /// A result that is not a finite number (never written out).
    #[error("{field} is not finite ({value}); {context}")]
    NotFinite {
        /// The result's name (e.g. `"isp_vacuum_m_s"`).
        field: String,
        /// The value (inf or NaN).
        value: f64,
        /// The inputs that produced it.
        context: String,
    },
    /// A batch file that cannot be read or written as a whole (header, I/O).
    #[error("{file}{}: {message}", line.map(|l| format!(" line {l}")).unwrap_or_default())]
    Batch {
        /// The file.
        file: String,
        /// 1-based line, where one applies.
        line: Option<u64>,
        /// What is wrong.
        message: String,
    },
    /// A species with no transport data was asked for its viscosity and no estimate is possible.
    #[error("transport: {0}")]
    Transport(String),
}

fn did_you_mean_text(names: &[String]) -> String {
    if names.is_empty() {
        String::new()
    } else {
        format!("; did you mean: {}?", names.join(", "))
    }
}

/// A number for a message: plain where short (`2`, `0.5`, `3000000`), else in exponent form
/// (`1e308`, `1e-15`), never hundreds of digits.
pub fn fmt_num(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-4..1e9).contains(&a) {
        let s = format!("{v}");
        if s.len() <= 14 {
            return s;
        }
        return format!("{v:.6}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string();
    }
    format!("{v:e}")
}

impl ThermoError {
    /// The same error with its input's name replaced where `map` knows a user-facing name
    /// (a command-line flag such as `--pc` for `pc_pa`, or a batch column).
    pub fn renamed(self, map: impl Fn(&str) -> Option<&'static str>) -> Self {
        match self {
            ThermoError::OutOfRange {
                field,
                value,
                bound,
            } => ThermoError::OutOfRange {
                field: map(field).unwrap_or(field),
                value,
                bound,
            },
            ThermoError::TemperatureOutOfRange {
                field,
                species,
                t_k,
                t_min_k,
                t_max_k,
            } => ThermoError::TemperatureOutOfRange {
                field: map(&field).map(String::from).unwrap_or(field),
                species,
                t_k,
                t_min_k,
                t_max_k,
            },
            ThermoError::Input { field, message } => ThermoError::Input {
                field: map(&field).map(String::from).unwrap_or(field),
                message,
            },
            e => e,
        }
    }

    pub(crate) fn range(field: &'static str, value: f64, bound: impl Into<String>) -> Self {
        ThermoError::OutOfRange {
            field,
            value,
            bound: bound.into(),
        }
    }
}
