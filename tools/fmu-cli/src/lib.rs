//! The `fmu` command's library: each subcommand is one module with an `Args` struct and a
//! `run` function; `csv` and `plot` are shared by the subcommands that read inputs and write
//! results, and by other tools that draw results the same way.

pub mod cosim;
pub mod csv;
pub mod info;
pub mod output;
pub mod plot;
pub mod simulate;
pub mod units;

pub use ::cosim::results::number;

/// Why a subcommand failed, as the sentence to print.
#[derive(Debug)]
pub struct Failure(pub String);

impl Failure {
    pub fn new(message: impl Into<String>) -> Failure {
        Failure(message.into())
    }
}

impl From<fmi_import::Error> for Failure {
    fn from(error: fmi_import::Error) -> Failure {
        Failure(error.to_string())
    }
}

impl From<::cosim::Error> for Failure {
    fn from(error: ::cosim::Error) -> Failure {
        Failure(error.to_string())
    }
}
