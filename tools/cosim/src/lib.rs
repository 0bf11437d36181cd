//! Co-simulation of FMI 2.0 Co-Simulation FMUs described as an SSP system.
//!
//! - [`ssp`]: `SystemStructure.ssd` as plain data;
//! - [`system`]: the structure with its FMUs opened (through `fmi-import`) and every connection
//!   and parameter binding resolved;
//! - [`master`]: the fixed-step master (Jacobi and Gauss–Seidel), also for one FMU;
//! - [`signals`]: input signals fed into a system from outside (tables of time and value);
//! - [`results`]: recorded variables and their CSV form.
//!
//! ```no_run
//! let system = cosim::System::load("field-work.ssp".as_ref())?;
//! let options = cosim::Options {
//!     start: None, stop: Some(10.0), step: 1e-3,
//!     algorithm: cosim::Algorithm::Jacobi, record: vec!["TractorEngine.y_d".into()], progress: false, extrapolate_inputs: false,
//! };
//! let results = cosim::run(&system, &options)?;
//! results.write_csv("out.csv".as_ref())?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! One FMU, a parameter and an input signal (what `fmu simulate` runs):
//!
//! ```no_run
//! let mut system = cosim::System::single(fmi_import::Fmu::open("TractorEngine.fmu")?);
//! system.bind(0, "c_d", cosim::ssp::Value::Real(250e3))?;
//! let ramp = cosim::Signal::new(vec![0.0, 2.0], vec![50.0, 250.0], cosim::Interpolation::Linear)?;
//! system.feed(0, "omega", ramp)?;
//! let options = cosim::Options {
//!     start: None, stop: Some(2.0), step: 1e-3,
//!     algorithm: cosim::Algorithm::Jacobi, record: vec!["TractorEngine.y_d".into()], progress: false, extrapolate_inputs: false,
//! };
//! let results = cosim::run(&system, &options)?;
//! assert!(results.ended.is_none(), "the FMU did not end the run early");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod master;
pub mod results;
pub mod signals;
pub mod ssp;
pub mod system;

use std::path::PathBuf;

pub use master::{run, Algorithm, Options};
pub use results::{Ending, Results};
pub use signals::{Interpolation, Signal};
pub use system::System;

/// What can go wrong loading or running a system; each says which file, component or variable.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("{}: {source}", .path.display())]
    Io { path: PathBuf, source: std::io::Error },
    #[error(transparent)]
    Ssp(#[from] ssp::SspError),
    #[error("{}: {message}", .file.display())]
    System { file: PathBuf, message: String },
    #[error("component \"{component}\": {source}")]
    Component { component: String, source: fmi_import::Error },
    #[error("no variable \"{name}\" to record (names are Component.variable)")]
    UnknownVariable { name: String },
    #[error("component \"{component}\" at t = {time} s: {source}")]
    Simulation { component: String, time: f64, source: fmi_import::Error },
    #[error("{0}")]
    Options(String),
}
