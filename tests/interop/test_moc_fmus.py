"""FMUs compiled by moc from examples/*.mo, in fmpy: validation, the FMI 2.0 schema, and the
non-linear rubber-metal support and pad isolator against independent integrations in numpy."""
import os
import subprocess
import sys
import zipfile

import fmpy
import numpy as np
import pytest
from lxml import etree


@pytest.fixture(scope="session")
def moc_fmus():
    folder = os.environ.get("MOC_FMUS")
    assert folder and os.path.isdir(folder), "MOC_FMUS must name the folder of the moc-compiled FMUs"
    return {name: os.path.join(folder, name + ".fmu") for name in ("TractorEngine", "RubberMount", "PadIsolator")}


@pytest.mark.parametrize("name", ["TractorEngine", "RubberMount", "PadIsolator"])
def test_fmpy_validate_and_schema(moc_fmus, name):
    fmu = moc_fmus[name]
    fmpy_cli = os.path.join(os.path.dirname(sys.executable), "fmpy")
    result = subprocess.run([fmpy_cli, "validate", fmu], capture_output=True, text=True)
    assert "No problems found" in result.stdout, result.stdout + result.stderr
    xsd = os.path.join(os.path.dirname(fmpy.__file__), "schema", "fmi2", "fmi2ModelDescription.xsd")
    schema = etree.XMLSchema(etree.parse(xsd))
    assert schema.validate(etree.fromstring(zipfile.ZipFile(fmu).read("modelDescription.xml"))), str(schema.error_log)


def rubber_force(delta, c0, delta_lin, k_prog):
    excess = abs(delta) - delta_lin
    if excess <= 0:
        return c0 * delta
    return np.sign(delta) * c0 * (delta_lin + excess * (1 + k_prog * excess / delta_lin))


def reference(omega, stop, h=1e-5, m=430.0, c0=300e3, alpha=3000.0, delta_lin=0.4e-3, k_prog=2.0, U=0.2326):
    """Classical Runge-Kutta on (theta, y, v), written here from the model's equations."""
    def f(s):
        theta, y, v = s
        F = rubber_force(y, c0, delta_lin, k_prog) + alpha * v
        return np.array([omega, v, (-F + U * omega**2 * np.sin(theta)) / m])
    s = np.zeros(3)
    samples = {}
    n = round(stop / h)
    every = round(1e-2 / h)
    for k in range(n):
        k1 = f(s); k2 = f(s + h / 2 * k1); k3 = f(s + h / 2 * k2); k4 = f(s + h * k3)
        s = s + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        if (k + 1) % every == 0:
            samples[round((k + 1) * h, 8)] = s[1]
    return samples


def test_rubber_mount_follows_an_independent_integration(moc_fmus):
    result = fmpy.simulate_fmu(moc_fmus["RubberMount"], stop_time=2.0, output_interval=1e-2,
                               start_values={"omega": 60.0}, relative_tolerance=1e-10)
    expected = reference(60.0, 2.0)
    scale = max(abs(v) for v in expected.values())
    assert scale > 1e-3, "the run must reach the progressive range of the support"
    worst = max(abs(y - expected[round(t, 8)]) for t, y in zip(result["time"], result["y"]) if t > 0)
    assert worst < 1e-6 * scale, worst / scale


def pad_isolator_reference(stop, interval, h=1e-5, m=120.0, k=4.7e5, x_p=0.5e-3, d=400.0, F0=12.0, omega=75.0):
    """Classical Runge-Kutta on (x, v) of examples/PadIsolator.mo, written here from its equations."""
    def f(t, x, v):
        F = k * x * (1 + (x / x_p) ** 2) + d * v
        return v, (F0 * np.sin(omega * t) - F) / m
    x = v = 0.0
    samples = {}
    every = round(interval / h)
    for j in range(round(stop / h)):
        t = j * h
        a1, b1 = f(t, x, v)
        a2, b2 = f(t + h / 2, x + h / 2 * a1, v + h / 2 * b1)
        a3, b3 = f(t + h / 2, x + h / 2 * a2, v + h / 2 * b2)
        a4, b4 = f(t + h, x + h * a3, v + h * b3)
        x += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        v += h / 6 * (b1 + 2 * b2 + 2 * b3 + b4)
        if (j + 1) % every == 0:
            samples[round((j + 1) * h, 8)] = x
    return samples


def test_pad_isolator_without_nominal_at_fmpy_tolerance(moc_fmus):
    """A 0.1 mm deflection without `nominal`, co-simulated by fmpy at tolerance 1e-6 on 20 ms
    steps: the FMU measures the state against its own magnitude (docs/numerics.md)."""
    fmu = moc_fmus["PadIsolator"]
    nominal = [v.nominal for v in fmpy.read_model_description(fmu).modelVariables if v.name == "x"]
    assert nominal == [None], "the example declares no nominal"
    result = fmpy.simulate_fmu(fmu, stop_time=2.0, output_interval=2e-2, relative_tolerance=1e-6)
    expected = pad_isolator_reference(2.0, 2e-2)
    values = list(expected.values()) + [0.0]
    span = max(values) - min(values)
    assert 0.5e-4 < max(abs(v) for v in values) < 2e-4, "the deflection is about 0.1 mm"
    worst = max(abs(x - expected[round(t, 8)]) for t, x in zip(result["time"], result["x"]) if t > 0)
    assert worst <= 1e-5 * span, worst / span
