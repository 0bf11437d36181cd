//! `fmi2-fuzz --calls N --seed S [--model tractor|bouncing]`: runs the call-sequence fuzzer
//! ([`fmu_tests::fuzz`]) against the packaged binary of TractorEngine (the default) or of
//! BouncingMass (the event model: state events inside fmi2DoStep, event iteration in Model
//! Exchange) and prints the report; exits with status 1 on a finding.

use fmu_tests::fuzz;

fn main() {
    let mut calls: u64 = 1_000_000;
    let mut seed: u64 = 1;
    let mut model = String::from("tractor");
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let value = |args: &mut dyn Iterator<Item = String>| -> u64 {
            args.next().and_then(|v| v.replace('_', "").parse().ok()).unwrap_or_else(|| {
                eprintln!("{arg} needs a number");
                std::process::exit(2)
            })
        };
        match arg.as_str() {
            "--calls" => calls = value(&mut args),
            "--seed" => seed = value(&mut args),
            "--model" => model = args.next().unwrap_or_default(),
            _ => {
                eprintln!("usage: fmi2-fuzz [--calls N] [--seed S] [--model tractor|bouncing]");
                std::process::exit(2);
            }
        }
    }
    let (binary, info) = match model.as_str() {
        "tractor" => (fmu_tests::unpacked_tractor_fmu().join("binaries/linux64/TractorEngine.so"), &tractor_engine::interface::INFO),
        "bouncing" => (fmu_tests::unpacked_bouncing_mass_fmu().join("binaries/linux64/BouncingMass.so"), &bouncing_mass::interface::INFO),
        other => {
            eprintln!("unknown model \"{other}\": tractor or bouncing");
            std::process::exit(2);
        }
    };
    let symbols = fuzz::symbols::Symbols::load(&binary).unwrap_or_else(|e| panic!("{e}"));
    println!("fuzzing {} with seed {seed}", binary.display());
    let report = fuzz::run(&symbols, info, calls, seed);
    print!("{}", fuzz::render(&report));
    if !report.findings.is_empty() {
        std::process::exit(1);
    }
}
