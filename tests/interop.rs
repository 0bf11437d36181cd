//! Interop with real hosts and importers: the plain C host, natively and under wine for the
//! Windows binaries ([`c_host`]), fmpy ([`fmpy`]), libcosim ([`libcosim`]), Dask
//! ([`dask_study`]), and the directional derivatives and model structure through the C API of
//! the packaged binaries ([`directional`]).
//!
//! One test program, so that the Windows build (a standard library compiled for the target, in
//! a target folder of its own, most of it one compiler process at a time) runs on one test
//! thread while the others, which wait on pip, on Python and on single-threaded simulations,
//! run one after another on the other. The test harness starts tests in the order of their
//! names: `c_host::win64` is the second.

mod c_host;
mod dask_study;
mod directional;
mod fmpy;
mod libcosim;
