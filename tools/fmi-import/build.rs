//! Compiles the host logger shim (`c/logger.c`): FMI 2.0's logger is a variadic C function,
//! which stable Rust can call but not define. Also tells the tests the target triple, which
//! they need to compile their C test FMU with `cc`.

fn main() {
    println!("cargo:rerun-if-changed=c/logger.c");
    cc::Build::new().file("c/logger.c").warnings(true).compile("fmi_import_logger");
    let target = std::env::var("TARGET").expect("cargo sets TARGET for build scripts");
    println!("cargo:rustc-env=FMI_IMPORT_TARGET={target}");
}
