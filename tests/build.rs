//! Compiles the C host logger the ABI tests hand to FMUs (a variadic C function, which stable
//! Rust cannot define).
fn main() {
    println!("cargo:rerun-if-changed=c/logger.c");
    cc::Build::new().file("c/logger.c").warnings(true).compile("fmu_tests_logger");
}
