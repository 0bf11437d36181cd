"""An independent frequency-domain reference for TractorEngine.fmu.

The matrices are written here from the energy expressions of the model (docs/model.md), with
the parameter values read from the FMU's modelDescription.xml, and the steady-state response
to the imbalance U*omega^2*sin(omega*t) is the complex solve (K - w^2 M + i w C) X = F.
"""
import numpy as np
from fmpy import read_model_description


def start_values(fmu):
    md = read_model_description(fmu)
    return {v.name: float(v.start) for v in md.modelVariables if v.start is not None and v.type in ("Real", "Integer")}


def matrices(p, c_d, alpha_d):
    m_tr, m_d, L, m1, d, J0 = p["m_tr"], p["m_d"], p["L"], p["m1"], p["d"], p["J0"]
    m_f = m_tr - m_d
    x_f = -m_d * d / m_f  # the frame's own centre of mass, behind the tractor's
    a = L * m1 / m_tr  # centre of mass to rear axle
    b = L - a  # centre of mass to front axle
    lam = p["l_s"] / p["l_g"]
    M = np.array([[m_f, m_f * x_f, 0.0], [m_f * x_f, J0, 0.0], [0.0, 0.0, m_d]])
    front, rear, mount = np.array([1.0, b, 0.0]), np.array([1.0, -a, 0.0]), lam * np.array([-1.0, -d, 1.0])
    K = p["c1"] * np.outer(front, front) + p["c2"] * np.outer(rear, rear) + c_d * np.outer(mount, mount)
    C = p["alpha1"] * np.outer(front, front) + p["alpha2"] * np.outer(rear, rear) + alpha_d * np.outer(mount, mount)
    return M, K, C


def power_unit_amplitude(p, omega, c_d, alpha_d):
    """Steady-state amplitude of y_d (m) at crank speed omega (k = 1)."""
    M, K, C = matrices(p, c_d, alpha_d)
    force = np.array([0.0, 0.0, p["U"] * omega**2])
    X = np.linalg.solve(K - omega**2 * M + 1j * omega * C, force)
    return abs(X[2])
