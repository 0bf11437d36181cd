//! The binary of BouncingMass.fmu: the FMI 2.0 common and co-simulation functions for the
//! bouncing-mass model. Nothing else belongs here; the model is the `bouncing-mass` crate.

fmu_runtime::export_fmi2!(bouncing_mass::BouncingMass);
