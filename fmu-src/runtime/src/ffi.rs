//! The C types of the FMI 2.0 API: a re-export of the workspace's one declaration of them,
//! the crate `fmi2-sys` (platform types, constants, the callback table, `fmi2EventInfo`, the
//! [`Status`] enum and one function-pointer type per FMI 2.0 function).
//!
//! `crate::ffi::*` is what the runtime's C ABI and `export_fmi2!` import.

pub use fmi2_sys::*;
