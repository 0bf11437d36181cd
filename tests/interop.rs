//! Interop with real hosts and importers: the plain C host, natively and under wine for the
//! Windows binaries ([`c_host`]), fmpy ([`fmpy`]) and libcosim ([`libcosim`]).
//!
//! One test program, so that its long runs overlap on the test threads: the Windows build (a
//! standard library compiled for the target, in a target folder of its own) beside the Python
//! suites. The test harness starts tests in the order of their names; `c_host::win64` comes
//! before `fmpy` and `libcosim`.

mod c_host;
mod fmpy;
mod libcosim;
