"""Compiles pymoca's test models that use `when` (github: pymoca/pymoca, test/models) with moc
and compares the FMUs, in Co-Simulation and in fmpy's Model Exchange, with a scipy integration
that locates the events itself (`solve_ivp` with event functions, restarted after each).

Of pymoca's models, BouncingBall.mo and Noise.mo use `when`. Noise.mo calls `noise_gaussian`
and `noise_uniform`, functions it does not define and Modelica does not have, so moc rejects
it (unknown function) as any Modelica tool must. BouncingBall.mo (drop from 10 m, restitution
0.9, `when height < 0 then reinit(velocity, -c*velocity)`) is compared over 20 s, before its
impacts accumulate at 27.1 s: the impact times and the height at every output point.

Usage (not part of the tests; needs fmpy, numpy and scipy; figures in docs/benchmarks.md):

    python3 tools/moc/scripts/pymoca_when.py /path/to/pymoca/test/models target/release/moc
"""
import os
import subprocess
import sys
import tempfile

import fmpy
import numpy as np
from scipy.integrate import solve_ivp


def scipy_reference(g, c, h0, stop):
    """Impact times, and a dense solution, by solve_ivp with the impact as a terminal event."""
    def f(t, s):
        return [s[1], -g]

    def impact(t, s):
        return s[0]
    impact.terminal, impact.direction = True, -1
    t, s, impacts, pieces = 0.0, [h0, 0.0], [], []
    while t < stop:
        sol = solve_ivp(f, (t, stop), s, events=impact, rtol=1e-12, atol=1e-12, dense_output=True, method="DOP853")
        pieces.append((t, sol.t[-1], sol.sol))
        if sol.status != 1:
            break
        t = sol.t_events[0][0]
        h, v = sol.y_events[0][0]
        impacts.append(t)
        s = [0.0, -c * v]
    return impacts, pieces


def at(pieces, t):
    for a, b, sol in pieces:
        if a <= t <= b:
            return sol(t)[0]
    raise ValueError(t)


def main():
    models, moc = sys.argv[1], sys.argv[2]
    out = tempfile.mkdtemp()
    for name in ["Noise", "BouncingBall"]:
        result = subprocess.run([moc, "build", os.path.join(models, name + ".mo"), "-o", os.path.join(out, name + ".fmu")], capture_output=True, text=True)
        print(f"{name}.mo: moc build exit {result.returncode}", (result.stderr.splitlines() or [""])[0])
    fmu = os.path.join(out, "BouncingBall.fmu")
    stop = 20.0
    impacts, pieces = scipy_reference(9.81, 0.9, 10.0, stop)
    print(f"scipy: {len(impacts)} impacts before {stop} s, the first at {impacts[0]:.12f} s")
    for kind, options in [("CoSimulation", {}), ("ModelExchange", {"relative_tolerance": 1e-12})]:
        for h in [1e-3, 1e-2, 0.1]:
            r = fmpy.simulate_fmu(fmu, fmi_type=kind, stop_time=stop, output_interval=h, output=["height", "velocity"], **options)
            height = max(abs(y - at(pieces, t)) for t, y in zip(r["time"], r["height"]))
            # An impact is where the velocity jumps upwards. Its time follows from the state at
            # the first output point after it: since the impact at t_k the height is the parabola
            # h = v·s + g·s²/2 with s = t − t_k, so s = (√(v² + 2·g·h) − v)/g.
            times = []
            for k in np.nonzero(np.diff(r["velocity"]) > 0)[0]:
                t, y, v = r["time"][k + 1], r["height"][k + 1], r["velocity"][k + 1]
                times.append(t - (np.sqrt(v * v + 2 * 9.81 * y) - v) / 9.81)
            errors = [abs(a - b) for a, b in zip(times, impacts)]
            print(f"{kind:13s} h = {h:<6}: {len(times)} impacts (scipy {len(impacts)}), impact times off by at most "
                  f"{max(errors):.2e} s, the height by at most {height:.2e} m")


if __name__ == "__main__":
    main()
