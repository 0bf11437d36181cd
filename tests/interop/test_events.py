"""Events through fmpy: BouncingMass.fmu (a mass dropped on a floor, state events at the
impacts) in Co-Simulation, where the FMU locates the impacts inside fmi2DoStep, and in Model
Exchange, where fmpy's CVode finds the sign changes of the event indicator and calls
fmi2NewDiscreteStates. Impact times are checked against the closed form, computed here."""
import math

import fmpy
import numpy as np
import pytest

from test_model_exchange import validate

H0, E, G, V_REST = 1.0, 0.5, 9.81, 0.01


def analytic_impacts(stop):
    """Impact times of the mass dropped at rest from H0 with restitution E, until the rebound
    speed falls below V_REST (then it rests) or the stop time."""
    v = math.sqrt(2 * G * H0)
    t = v / G
    times = []
    while t <= stop:
        times.append(t)
        v *= E
        if v < V_REST:
            break
        t += 2 * v / G
    return np.array(times)


def impact_times(result):
    """The distinct values the discrete output t_impact took (0 before the first impact)."""
    values = np.unique(result["t_impact"])
    return values[values > 0]


def test_bouncing_mass_validates(bouncing_fmu):
    validate(bouncing_fmu)
    md = fmpy.read_model_description(bouncing_fmu)
    assert md.numberOfEventIndicators == 1
    assert md.modelExchange is not None and md.coSimulation is not None


@pytest.mark.parametrize("step", [1e-3, 1e-2, 0.1])
def test_co_simulation_locates_impacts_at_any_step(bouncing_fmu, step):
    result = fmpy.simulate_fmu(bouncing_fmu, stop_time=3.0, step_size=step, output_interval=step,
                               output=["h", "t_impact", "impacts"])
    expected = analytic_impacts(3.0)
    assert result["impacts"][-1] == len(expected)
    # At each communication point t_impact is the last impact before it, however many impacts
    # the step held (up to 4 in a 0.1 s step near the end of the bouncing).
    for t, t_impact, impacts in zip(result["time"], result["t_impact"], result["impacts"]):
        before = expected[expected <= t + 1e-12]
        assert impacts == len(before), (t, impacts, before)
        if len(before):
            assert abs(t_impact - before[-1]) <= 1e-9, (t, t_impact, before[-1])
    assert np.min(result["h"]) >= 0.0


def test_model_exchange_under_cvode_finds_the_impacts(bouncing_fmu):
    result = fmpy.simulate_fmu(bouncing_fmu, fmi_type="ModelExchange", solver="CVode", stop_time=3.0,
                               relative_tolerance=1e-10, output_interval=1e-3, output=["h", "t_impact", "impacts"])
    expected = analytic_impacts(3.0)
    found = impact_times(result)
    assert len(found) == len(expected) == result["impacts"][-1], (found, expected)
    # CVode's root finding locates the sign change of the event indicator to its own tolerance.
    assert np.max(np.abs(found - expected)) <= 1e-6, np.abs(found - expected)
    assert np.min(result["h"]) >= -1e-9
