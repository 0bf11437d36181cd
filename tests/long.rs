//! The package's long runs in one test program, so that they overlap on the test threads: the
//! Windows build (a standard library compiled for the target, in a target folder of its own)
//! runs on one thread while the others share the other. Each module is the test file it names:
//!
//! - [`c_host`]: the plain C host, natively, and under wine for the Windows binaries
//!   ([`c_host::win64`]);
//! - [`dask_study`]: a study on Dask against the same study run locally;
//! - [`directional`]: directional derivatives and the model structure against central
//!   differences;
//! - [`fmpy`] and [`libcosim`]: the Python importers;
//! - [`nominal`]: the integrators' error scale on a state far from 1.
//!
//! The test harness starts tests in the order of their names: `c_host::win64` is the second.
//! Tests that load a binary shared by other tests' instances and call it with invalid
//! arguments (the fuzzer, the C ABI checks) and the test that sets `PYTHONHOME` keep programs of
//! their own.

mod c_host;
mod dask_study;
mod directional;
mod fmpy;
mod libcosim;
mod nominal;
