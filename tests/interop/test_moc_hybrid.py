"""Hybrid models compiled by moc (tools/moc/tests/fixtures/hybrid) in fmpy's Model Exchange,
CVode locating the state events from the FMUs' event indicators, against the analytic
solutions the Co-Simulation test (tools/moc/tests/hybrid.rs) also uses; and fmpy validate and
the FMI 2.0 schema on each FMU."""
import os
import subprocess
import sys
import zipfile

import fmpy
import numpy as np
import pytest
from lxml import etree

NAMES = ["BouncingBall", "BumpStop", "SampledPI", "Hysteresis", "Terminated"]


@pytest.fixture(scope="session")
def hybrid():
    folder = os.environ.get("MOC_HYBRID")
    assert folder and os.path.isdir(folder), "MOC_HYBRID must name the folder of the hybrid FMUs"
    return {name: os.path.join(folder, name + ".fmu") for name in NAMES}


def me(fmu, **kw):
    return fmpy.simulate_fmu(fmu, fmi_type="ModelExchange", **kw)


def distinct_positive(values):
    out = []
    for x in values:
        if x > 0 and (not out or out[-1] != x):
            out.append(float(x))
    return out


@pytest.mark.parametrize("name", NAMES)
def test_validate_and_schema(hybrid, name):
    fmpy_cli = os.path.join(os.path.dirname(sys.executable), "fmpy")
    result = subprocess.run([fmpy_cli, "validate", hybrid[name]], capture_output=True, text=True)
    assert "No problems found" in result.stdout, result.stdout + result.stderr
    xsd = os.path.join(os.path.dirname(fmpy.__file__), "schema", "fmi2", "fmi2ModelDescription.xsd")
    schema = etree.XMLSchema(etree.parse(xsd))
    xml = etree.fromstring(zipfile.ZipFile(hybrid[name]).read("modelDescription.xml"))
    assert schema.validate(xml), str(schema.error_log)
    md = fmpy.read_model_description(hybrid[name])
    assert md.modelExchange is not None and md.coSimulation is not None
    # The variables moc makes for the events stay inside the FMU.
    assert not any(v.name.startswith(("pre(", "relation(", "condition(")) for v in md.modelVariables)


def test_bouncing_ball_impacts_at_the_analytic_times(hybrid):
    e, g = 0.8, 9.81
    v1 = np.sqrt(2 * g)
    times = [v1 / g]
    for k in range(1, 10):
        times.append(times[-1] + 2 * e**k * v1 / g)
    r = me(hybrid["BouncingBall"], stop_time=6.0, output_interval=1e-3, relative_tolerance=1e-12,
           output=["h", "v", "t_impact", "impacts", "flying"])
    seen = distinct_positive(r["t_impact"])
    assert len(seen) >= 10
    errors = [abs(a - b) for a, b in zip(seen, times)]
    assert max(errors) <= 1e-9, errors
    # At rest once a rebound is slower than v_min = 0.01 m/s: the 28th impact.
    assert r["impacts"][-1] == 28 and not r["flying"][-1] and r["v"][-1] == 0.0 and abs(r["h"][-1]) < 1e-9
    assert r["h"].min() > -1e-9


def test_bump_stop_contacts_at_the_analytic_instants(hybrid):
    m, k, c, v0 = 2.0, 2e5, 1e-3, 0.1
    contacts = [c / v0]
    while contacts[-1] + np.pi / np.sqrt(k / m) + 2 * c / v0 < 0.2:
        contacts.append(contacts[-1] + np.pi / np.sqrt(k / m) + 2 * c / v0)
    r = me(hybrid["BumpStop"], stop_time=0.2, output_interval=1e-3, relative_tolerance=1e-12,
           output=["x", "t_contact", "contacts"])
    seen = distinct_positive(r["t_contact"])
    assert len(seen) == len(contacts) == r["contacts"][-1], (seen, contacts)
    errors = [abs(a - b) for a, b in zip(seen, contacts)]
    assert max(errors) <= 1e-9, errors
    # Into each stop by no more than v0/ω.
    assert np.abs(r["x"]).max() <= c + v0 / np.sqrt(k / m) * (1 + 1e-6)


def test_sampled_pi_acts_at_the_sample_instants(hybrid):
    T, Ts, kp, ki, ref = 0.5, 0.1, 2.0, 1.0, 1.0
    y, integral, at = 0.0, 0.0, []
    for _ in range(21):
        integral += Ts * (ref - y)
        u = kp * (ref - y) + ki * integral
        at.append((y, u))
        y = u + (y - u) * np.exp(-Ts / T)
    r = me(hybrid["SampledPI"], stop_time=2.0, output_interval=1e-2, relative_tolerance=1e-12,
           output=["y", "u", "t_sample", "samples"])
    # The samples happen at start + k·interval, the nextEventTime the FMU reports (fmpy puts a
    # time event within rounding of an output point on the point).
    samples = distinct_positive(r["t_sample"])
    assert len(samples) == 20 and max(abs(s - k * Ts) for s, k in zip(samples, range(1, 21))) <= 1e-12, samples
    worst = 0.0
    for t, y in zip(r["time"], r["y"]):
        k = int(np.floor(t / Ts + 1e-9))
        y_k, u_k = at[k]
        worst = max(worst, abs(y - (u_k + (y_k - u_k) * np.exp(-(t - k * Ts) / T))))
    assert worst <= 1e-9, worst
    assert r["samples"][-1] == 21


def test_hysteresis_switches_at_the_analytic_times(hybrid):
    low, high, w = -0.2, 0.5, 2.0
    on = [(np.arcsin(high) + 2 * np.pi * k) / w for k in range(4)]
    off = [(np.pi + np.arcsin(-low) + 2 * np.pi * k) / w for k in range(3)]
    r = me(hybrid["Hysteresis"], stop_time=10.0, output_interval=1e-2, output=["on", "t_on", "t_off", "switches"])
    seen_on, seen_off = distinct_positive(r["t_on"]), distinct_positive(r["t_off"])
    assert len(seen_on) == 4 and len(seen_off) == 3, (seen_on, seen_off)
    assert max(abs(a - b) for a, b in zip(seen_on + seen_off, on + off)) <= 1e-9
    assert r["switches"][-1] == 7


def test_terminate_ends_the_simulation_where_the_model_asks(hybrid):
    r = me(hybrid["Terminated"], stop_time=10.0, output_interval=0.1)
    assert abs(r["time"][-1] - 4.0) <= 1e-9 and abs(r["level"][-1] - 1.0) <= 1e-9
    r = fmpy.simulate_fmu(hybrid["Terminated"], fmi_type="CoSimulation", stop_time=10.0, output_interval=0.1)
    assert abs(r["time"][-1] - 4.0) <= 1e-9, r["time"][-5:]
