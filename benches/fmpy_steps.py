"""Communication steps per second of TractorEngine.fmu through fmpy's FMU2Slave, with a constant
step and with the step a float-grid host computes, h = (k+1)·1e-3 − k·1e-3.

Each step is what a master does per communication point: fmi2DoStep, then fmi2GetReal of four
outputs (y_d, phi, F_d, y1). The two runs alternate, `--rounds` times each, and the best rate of
each is printed (the machine is shared; the best round is the least disturbed one).

Run (the tests' venv, made by tests/lib.rs::python_env() in .venv-interop/):

    cargo run --release -p fmu-build                           # writes target/fmu/TractorEngine.fmu
    .venv-interop/bin/python benches/fmpy_steps.py target/fmu/TractorEngine.fmu
"""
import argparse
import shutil
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def run(fmu_dir, description, steps, grid):
    vr = {v.name: v.valueReference for v in description.modelVariables}
    outputs = [vr[name] for name in ("y_d", "phi", "F_d", "y1")]
    slave = FMU2Slave(guid=description.guid, unzipDirectory=fmu_dir,
                      modelIdentifier=description.coSimulation.modelIdentifier, instanceName="bench")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    h = 1e-3
    # The communication points and steps, computed before the clock starts so that both runs
    # time the same Python work: a constant h with the time accumulated as t + h, or the grid.
    if grid:
        points = [(k * h, (k + 1) * h - k * h) for k in range(steps)]
    else:
        points, t = [], 0.0
        for _ in range(steps):
            points.append((t, h))
            t += h
    start = time.perf_counter()
    for t, step in points:
        slave.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        slave.getReal(outputs)
    elapsed = time.perf_counter() - start
    slave.terminate()
    slave.freeInstance()
    return steps / elapsed


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("fmu")
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    description = read_model_description(args.fmu)
    fmu_dir = extract(args.fmu)
    try:
        best = {False: 0.0, True: 0.0}
        for _ in range(args.rounds):
            for grid in (False, True):
                best[grid] = max(best[grid], run(fmu_dir, description, args.steps, grid))
        constant, grid = best[False], best[True]
        print(f"constant h = 1e-3:               {constant:10.0f} steps/s")
        print(f"grid h = (k+1)*1e-3 - k*1e-3:    {grid:10.0f} steps/s  ({100.0 * (grid / constant - 1.0):+.1f} %)")
    finally:
        shutil.rmtree(fmu_dir, ignore_errors=True)


if __name__ == "__main__":
    main()
