"""Model Exchange: the FMUs on the runtime integrated by fmpy's own solvers (CVode and forward
Euler) through fmi2GetDerivatives & co., checked against the same FMUs' Co-Simulation results
and against independent references."""
import os
import subprocess
import sys

import fmpy
import numpy as np
import pytest

from test_moc_fmus import moc_fmus, reference as rubber_mount_reference  # noqa: F401 (fixture)
from test_table_fmus import table, table_fmus  # noqa: F401 (fixture)


def me(fmu, solver, **kwargs):
    return fmpy.simulate_fmu(fmu, fmi_type="ModelExchange", solver=solver, **kwargs)


def validate(fmu):
    fmpy_cli = os.path.join(os.path.dirname(sys.executable), "fmpy")
    result = subprocess.run([fmpy_cli, "validate", fmu], capture_output=True, text=True)
    assert "No problems found" in result.stdout, result.stdout + result.stderr


def test_every_fmu_declares_model_exchange_and_validates(tractor_fmu, table_fmus, moc_fmus):
    for fmu in (tractor_fmu, table_fmus["LoadProfile"], moc_fmus["RubberMount"]):
        md = fmpy.read_model_description(fmu)
        assert md.modelExchange is not None and md.coSimulation is not None, fmu
        assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier
        validate(fmu)


@pytest.fixture(scope="module")
def tractor_cs(tractor_fmu):
    return fmpy.simulate_fmu(tractor_fmu, stop_time=30.0, output_interval=1e-3,
                             start_values={"omega": 200.0}, output=["y_d"])


def test_tractor_engine_under_cvode_matches_co_simulation(tractor_fmu, tractor_cs):
    result = me(tractor_fmu, "CVode", stop_time=30.0, output_interval=1e-3, relative_tolerance=1e-10,
                start_values={"omega": 200.0}, output=["y_d"])
    assert np.array_equal(result["time"], tractor_cs["time"])
    steady = tractor_cs["time"] >= 20.0
    amplitude = 0.5 * (tractor_cs["y_d"][steady].max() - tractor_cs["y_d"][steady].min())
    assert abs(amplitude - 0.55e-3) < 0.1 * 0.55e-3, amplitude
    worst = np.max(np.abs(result["y_d"] - tractor_cs["y_d"])) / amplitude
    # Measured 3.3e-8 (fmpy 0.3.32, CVode at 1e-10); 1e-7 leaves a factor 3.
    assert worst <= 1e-7, worst


def test_tractor_engine_under_euler_converges_to_co_simulation_at_first_order(tractor_fmu):
    errors = {}
    for h in (1e-4, 1e-5):
        cs = fmpy.simulate_fmu(tractor_fmu, stop_time=0.2, output_interval=h,
                               start_values={"omega": 200.0}, output=["y_d"])
        result = me(tractor_fmu, "Euler", stop_time=0.2, output_interval=h, step_size=h,
                    start_values={"omega": 200.0}, output=["y_d"])
        assert np.array_equal(result["time"], cs["time"])
        errors[h] = np.max(np.abs(result["y_d"] - cs["y_d"])) / np.max(np.abs(cs["y_d"]))
    assert errors[1e-5] < 1e-3, errors
    # Forward Euler is first order: a tenth of the step, a tenth of the error.
    assert 8.0 < errors[1e-4] / errors[1e-5] < 12.0, errors


@pytest.mark.parametrize("solver", ["CVode", "Euler"])
def test_load_profile_follows_its_table(table_fmus, solver):
    header, data = table("ploughing.csv")
    result = me(table_fmus["LoadProfile"], solver, stop_time=60.0, output_interval=0.01, step_size=0.01)
    for i, column in enumerate(header[1:], start=1):
        expected = np.interp(result["time"], data[:, 0], data[:, i])
        assert np.max(np.abs(result[column] - expected)) <= 1e-9 * np.max(np.abs(expected)), column


def test_rubber_mount_under_cvode_follows_an_independent_integration(moc_fmus):
    result = me(moc_fmus["RubberMount"], "CVode", stop_time=2.0, output_interval=1e-2,
                start_values={"omega": 60.0}, relative_tolerance=1e-10)
    expected = rubber_mount_reference(60.0, 2.0)
    scale = max(abs(v) for v in expected.values())
    assert scale > 1e-3, "the run must reach the progressive range of the support"
    worst = max(abs(y - expected[round(t, 8)]) for t, y in zip(result["time"], result["y"]) if t > 0)
    assert worst < 1e-6 * scale, worst / scale


def test_rubber_mount_under_euler_is_close_to_the_independent_integration(moc_fmus):
    result = me(moc_fmus["RubberMount"], "Euler", stop_time=0.5, output_interval=1e-5, step_size=1e-5,
                start_values={"omega": 60.0}, output=["y"])
    expected = rubber_mount_reference(60.0, 0.5)
    scale = max(abs(v) for v in expected.values())
    sampled = {round(t, 8): y for t, y in zip(result["time"], result["y"])}
    worst = max(abs(sampled[t] - y) for t, y in expected.items())
    assert worst < 1e-2 * scale, worst / scale
