"""FMU state through fmpy: the capability flags, and a branch from a warm state that replays
bitwise, in the same instance and in a second instance from the serialized bytes."""
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

STEP = 1e-3


def instance(path, md, unzipped, name):
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal([vr["omega"], vr["c_d3"]], [200.0, 1e12])  # non-linear: Dormand-Prince
    fmu.exitInitializationMode()
    return fmu, vr


def run(fmu, vr, t, steps):
    outputs = [vr[n] for n in ("y1", "y2", "phi", "y_d", "F_d")]
    rows = []
    for _ in range(steps):
        fmu.doStep(t, STEP)
        t += STEP
        rows.append(fmu.getReal(outputs))
    return np.array(rows), t


def test_capability_flags(tractor_fmu):
    cs = read_model_description(tractor_fmu).coSimulation
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate


def test_branches_from_a_warm_state_replay_bitwise(tractor_fmu):
    md = read_model_description(tractor_fmu)
    unzipped = extract(tractor_fmu)
    fmu, vr = instance(tractor_fmu, md, unzipped, "warm")
    _, t = run(fmu, vr, 0.0, 2000)
    warm = fmu.getFMUstate()
    fmu.setReal([vr["c_d"]], [250e3])
    original, _ = run(fmu, vr, t, 1000)

    fmu.setFMUstate(warm)
    fmu.setReal([vr["c_d"]], [250e3])
    again, _ = run(fmu, vr, t, 1000)
    assert np.array_equal(again.view(np.uint64), original.view(np.uint64))

    fmu.setFMUstate(warm)
    fmu.setReal([vr["c_d"]], [350e3])
    stiffer, _ = run(fmu, vr, t, 1000)
    assert not np.array_equal(stiffer, original)

    saved = fmu.serializeFMUstate(warm)
    other, _ = instance(tractor_fmu, md, unzipped, "other")
    state = other.deSerializeFMUstate(saved)
    other.setFMUstate(state)
    other.setReal([vr["c_d"]], [250e3])
    restored, _ = run(other, vr, t, 1000)
    assert np.array_equal(restored.view(np.uint64), original.view(np.uint64))
    for f, s in ((fmu, warm), (other, state)):
        f.freeFMUstate(s)
        f.terminate()
        f.freeInstance()
