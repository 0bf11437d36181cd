"""Fixtures of the interop tests: the FMU under test, handed over by the Rust test runner."""
import os

import pytest


@pytest.fixture(scope="session")
def tractor_fmu():
    path = os.environ.get("TRACTOR_FMU")
    assert path and os.path.isfile(path), "TRACTOR_FMU must name the packaged TractorEngine.fmu"
    return path


@pytest.fixture(scope="session")
def bouncing_fmu():
    path = os.environ.get("BOUNCING_FMU")
    assert path and os.path.isfile(path), "BOUNCING_FMU must name the packaged BouncingMass.fmu"
    return path
