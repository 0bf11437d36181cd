"""start_steady through fmpy: a run started on the periodic steady state at t = 25 s, with the
crank angle a run from rest has there (theta_0 = omega * 25 s), gives the y_d that run from rest
gives on [25, 26] s, once its start transient has died out."""
import fmpy
import numpy as np


def test_a_steady_start_continues_the_settled_run_from_rest(tractor_fmu):
    omega = 200.0
    rest = fmpy.simulate_fmu(tractor_fmu, stop_time=26.0, output_interval=1e-3,
                             start_values={"omega": omega}, output=["y_d"])
    steady = fmpy.simulate_fmu(tractor_fmu, start_time=25.0, stop_time=26.0, output_interval=1e-3,
                               start_values={"omega": omega, "theta_0": omega * 25.0, "start_steady": True},
                               output=["y_d"])
    settled = rest["y_d"][rest["time"] >= 25.0 - 1e-9]
    y = steady["y_d"]
    assert len(settled) == len(y) == 1001
    amplitude = (y.max() - y.min()) / 2
    assert 5e-4 < amplitude < 6e-4
    assert np.abs(y - settled).max() <= 1e-6 * amplitude
    # From rest, the first second is not the steady motion.
    assert np.abs(rest["y_d"][:1001] - settled).max() > 0.1 * amplitude
