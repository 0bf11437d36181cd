//! Interop with real hosts and importers: the plain C host, natively and under wine for the
//! Windows binaries ([`c_host`]), fmpy ([`fmpy`]) and libcosim ([`libcosim`]).
//!
//! One test program, so that the Windows build (a standard library compiled for the target, in
//! a target folder of its own) runs on one test thread while the Python suites, which wait on
//! pip and on single-threaded simulations, run on the other. The test harness starts tests in
//! the order of their names: `c_host::win64` is the second.

mod c_host;
mod fmpy;
mod libcosim;
