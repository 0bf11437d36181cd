"""Compiles the pymoca test models that moc accepts (github: pymoca/pymoca, test/models) and
compares each FMU, simulated in Co-Simulation by fmpy, with a reference written here: the
model's equations re-derived by hand from its .mo file and integrated by scipy's `solve_ivp`
(DOP853, rtol = atol = 1e-12), or a closed form, or (for models with nothing to integrate)
values worked out by hand or by `scipy.optimize.fsolve` on the equations transcribed here.

Each case is a model, the start values given to fmpy (where the model's own starts make every
variable identically zero, a second run with non-zero starts or inputs is added), a stop time
and a reference `ref(t, params) -> {variable: array}`. The FMU is simulated with an output
interval of 0.01 s (0.005 s for BouncingBall) and `relative_tolerance=1e-10`, which moc's
runtime takes from `fmi2SetupExperiment`.

Error measure: at every output point e = |moc - ref| / max(1, |ref|), i.e. the relative error
where |ref| > 1 and the absolute error where |ref| <= 1 (values near 0). A run passes if
max e <= 1e-6 over all compared variables and output points. The table also prints the max
absolute error.

Several of pymoca's models are test fixtures for its own compiler passes (array parsing, alias
and iterative simplification, name lookup in extends/redeclare, modification checks) rather
than simulation models; those are marked "fixture" and what they compute is still checked.

Usage (not part of the tests; needs fmpy, numpy and scipy; figures in docs/benchmarks.md):

    python3 tools/moc/scripts/pymoca_compare.py /path/to/pymoca/test/models target/release/moc
"""
import math
import os
import subprocess
import sys
import tempfile

import fmpy
import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve

TOL = 1e-6


def integrate(f, y0, t):
    """solve_ivp at the output points t, DOP853, rtol = atol = 1e-12; returns y[state][point]."""
    sol = solve_ivp(f, (t[0], t[-1]), y0, method="DOP853", rtol=1e-12, atol=1e-12, t_eval=t)
    assert sol.success, sol.message
    return sol.y


def const(t, value):
    return np.full(len(t), float(value))


# --- references, one per model -------------------------------------------------------------

def ref_bias(t, p):
    # Aircraft.mo, last model Bias: y = u + b
    return {"y": const(t, p["u"] + p["b"])}


def ref_alias(t, p):
    # der(x) = 1, x(0) = 0; y = x; z = -y; u = w
    x = p.get("x", 0.0) + t
    return {"x": x, "y": x, "z": -x, "u": const(t, p["w"])}


ARRAY3D = [[[-5.326999, 54.050758, 0.0], [-1.0, 0.0, 0.0]],
           [[0.000426, -0.001241, 2.564056], [-1.0, 0.0, 0.0]],
           [[2.577975, -5.203480, 0.0], [-1.0, 0.0, 0.0]],
           [[13.219650, -3.097600, -7.551339], [-1.0, 0.0, 0.0]]]


def ref_array3d(t, p):
    return {f"x[{i + 1},{j + 1},{k + 1}]": const(t, v)
            for i, a in enumerate(ARRAY3D) for j, b in enumerate(a) for k, v in enumerate(b)}


def ref_array_expand(t, p):
    x = [[-5.326999, 54.050758, 0.0], [-1.0, 0.0, 0.0]]
    out = {f"x[{i + 1},{j + 1}]": const(t, v) for i, r in enumerate(x) for j, v in enumerate(r)}
    for name in ["y", "z"]:
        out.update({f"{name}[{i},{j}]": const(t, -999) for i in (1, 2) for j in (1, 2)})
    return out


def bouncing_ball(t, p):
    """der(h) = v, der(v) = -g; at h = 0 (falling) v := -c v. solve_ivp with a terminal event,
    restarted after each impact; evaluated at the output points by the dense solutions."""
    g, c = 9.81, 0.9
    def f(_, s):
        return [s[1], -g]
    def impact(_, s):
        return s[0]
    impact.terminal, impact.direction = True, -1
    t0, s, pieces = 0.0, [10.0, 0.0], []
    while t0 < t[-1]:
        sol = solve_ivp(f, (t0, t[-1]), s, method="DOP853", rtol=1e-12, atol=1e-12, events=impact, dense_output=True)
        pieces.append((t0, sol.t[-1], sol.sol))
        if sol.status != 1:
            break
        t0 = sol.t_events[0][0]
        s = [0.0, -c * sol.y_events[0][0][1]]
    y = np.array([next(sol for a, b, sol in pieces if a <= ti <= b)(ti) for ti in t]).T
    return {"height": y[0], "velocity": y[1]}


def ref_builtin(t, p):
    # y = sin(time); z = cos(x); w = min(y, z); u = abs(w)
    y, z = np.sin(t), const(t, math.cos(p["x"]))
    w = np.minimum(y, z)
    return {"y": y, "z": z, "w": w, "u": np.abs(w)}


def ref_conflicting_alias(t, p):
    # der(x) = x, x(0) = start = p1; alias_neg = -x; alias_pos = x (its start 4 is only a guess)
    x = integrate(lambda _, s: [s[0]], [p["p1"]], t)[0]
    return {"x": x, "alias_neg": -x, "alias_pos": x}


def ref_custom_units(t, p):
    return {"dummy_parameter": const(t, 10.0)}


def ref_duplicate_state(t, p):
    # der(x) + der(y) = 1, der(x) = 2  =>  der(y) = -1
    return {"x": 2 * t, "y": -t}


def ref_exponential(t, p):
    # der(x) = -x + u with u constant, x(0) = 0
    x = integrate(lambda _, s: [-s[0] + p["u"]], [0.0], t)[0]
    return {"x": x}


def ref_extends_modification(t, p):
    # e.HQ is an unconnected inside connector: e.HQ.Q = 0 (spec 9.2). der(V) = Q = 0, so
    # V = V(0); V = A (H - H_b)  =>  H = V/A + H_b, A = 1000, H_b = -2.
    v0 = p.get("e.V", 0.0)
    return {"e.V": const(t, v0), "e.HQ.Q": const(t, 0.0), "e.HQ.H": const(t, v0 / 1000.0 - 2.0)}


def ref_extends_order(t, p):
    # extends A(redeclare model AT = BT) must find P.M.B.BT (m = 0), not P.BT (m = -1) nor A.AT (m = -10)
    return {"at.m": const(t, 0.0), "at.x": const(t, 0.0), "bt.x": const(t, 0.0)}


def ref_if_else(t, p):
    x, y_max = p["x"], 10.0
    y2, y3 = (y_max, 100.0) if x > 1 else (y_max + 1, 1000.0) if x > 2 else (0.0, 10000.0)
    return {"y1": const(t, (1 if x > 0 else 0) * y_max), "y2": const(t, y2), "y3": const(t, y3)}


def ref_inheritance(t, p):
    # Sub: der(x) = k x with k = -1 (modified), x + y = 3
    x = integrate(lambda _, s: [-s[0]], [p.get("x", 0.0)], t)[0]
    return {"x": x, "y": 3.0 - x}


def ref_inline_assignment(t, p):
    # input Real y = x: the binding is the equation y = x, so x follows the input
    return {"x": const(t, p["y"])}


def ref_iterative(t, p):
    # f = 0, g = 1, h = g, f = z - h  =>  z = 1; der(x) = 10 + z = 11
    return {"x": 11 * t, "z": const(t, 1.0), "f": const(t, 0.0), "g": const(t, 1.0), "h": const(t, 1.0)}


LARGE_UNKNOWNS = ("a b c d e f g h i l m n o p q r s t u v z aa ab ac ad ae af ag ah ai al am an ao ap "
                  "ar as at av au az ba bb bc bd be bf bg bh bi bl bm bn bo bp bq br bs bt bu bv bz ca cb").split()


def large_residuals(x, p):
    """IterativeSimplificationLarge.mo's equations (all but der(aq)), transcribed as residuals."""
    v = dict(zip(LARGE_UNKNOWNS, x))
    a, b, c, d, e, f, g, h, i, l, m, n, o = (v[k] for k in "a b c d e f g h i l m n o".split())
    A, D, F, I, M, N = 1000.0, 300.15, 1000.0, 300.15, 183.0, 0.92
    B, G, O = D, I, N
    C, E, H, L, P, Q, R = (p.get(k, dflt) for k, dflt in
                           [("C", 0.0), ("E", 0.0), ("H", 0.0), ("L", 0.0), ("P", 1000.0), ("Q", 500.0), ("R", 500.0)])
    V = v
    return [
        a - A, a - (c - e), 0.0 - (d + f), b - d, V["q"] - C * (1.0 + E * (V["p"] - D)),
        g - V["q"] * h, o - g * h, g - (i - m), 0.0 - (l + n), h - l, V["p"] - B, V["z"] - F,
        V["z"] - (V["ab"] - V["ad"]), 0.0 - (V["ac"] + V["ae"]), V["aa"] - V["ac"],
        V["ap"] - H * (1.0 + L * (V["ao"] - I)), V["af"] - V["ap"] * V["ag"], V["an"] - V["af"] * V["ag"],
        V["af"] - (V["ah"] - V["al"]), 0.0 - (V["ai"] + V["am"]), V["ag"] - V["ai"], V["ao"] - G,
        V["ar"] - 0.0, V["r"] - (V["s"] - V["u"]), V["at"] - V["az"],
        V["av"] + V["at"] - (V["au"] + V["bb"]), V["av"] - V["ba"], V["bi"] - (-V["bc"]) * V["bd"],
        V["bc"] - (V["be"] - V["bg"]), 0.0 - (V["bf"] + V["bh"]), V["bd"] - V["bf"],
        V["br"] - (-V["bl"]) * V["bm"], V["bl"] - (V["bn"] - V["bp"]), 0.0 - (V["bo"] + V["bq"]),
        V["bm"] - V["bo"], V["bs"] - 0.0,
        V["bv"] + min(V["bu"] * N - M, V["bu"] / O - M), V["bz"] - (V["bu"] + V["bv"]), V["cb"] - V["ca"],
        d + V["bf"], f + l + V["bt"], n + V["bh"], V["t"] + V["bo"], V["v"] + V["bq"],
        -V["t"] + V["ac"], V["ae"] + V["ai"] + V["as"], -V["v"] + V["am"], V["ab"] - V["s"],
        V["ah"] - V["ad"], V["ah"] - V["ar"], V["al"] - V["u"], V["at"] + V["br"], V["av"] + V["bv"],
        V["bb"] + V["ca"], V["bi"] + V["bu"], Q - V["az"], V["au"] - P, V["s"] - V["bn"],
        V["u"] - V["bp"], i - e, i - V["bs"], V["bg"] - m, V["be"] - c, R - V["ba"],
    ]


def ref_iterative_large(t, p):
    x, info, ok, msg = fsolve(large_residuals, np.ones(len(LARGE_UNKNOWNS)), args=(p,), xtol=1e-14, full_output=True)
    assert ok == 1, msg
    assert max(abs(r) for r in large_residuals(x, p)) < 1e-9
    sol = dict(zip(LARGE_UNKNOWNS, x))
    out = {k: const(t, val) for k, val in sol.items()}
    out["aq"] = 0.7 + 3.584740913483079e-06 * sol["t"] * t   # der(aq) = 3.58e-6 t, aq(0) = 0.7 fixed
    return out


def ref_modification_typo(t, p):
    # Good2: B b(X = 3) is the binding equation b.X = 3
    return {"b.X": const(t, 3.0)}


def ref_negative_alias(t, p):
    x = integrate(lambda _, s: [s[0]], [p.get("x", 0.0)], t)[0]
    return {"x": x, "alias": -x}


def ref_nested_for(t, p):
    return {f"x[{i},{j}]": const(t, i + j) for i in range(1, 11) for j in range(1, 21)}


def ref_parameter_scope(t, p):
    # nc(p = p) binds nc.p to ScopeTest's p (the modification is looked up outside nc); der(x) = nc.p
    return {"x": p.get("p", 1.0) * t, "nc.p": const(t, p.get("p", 1.0))}


QUAD_STATES = ["phi", "theta", "psi", "P", "Q", "R", "x", "y", "z", "U", "V", "W"]


def quad_rhs(_, s, m=1.0):
    phi, theta, psi, P, Q, R, x, y, z, U, V, W = s
    dP, dQ, dR = -P - phi, -Q - theta, -R - psi          # der(P) = M_x = -P - phi, J = 1 unused
    dU = (-x + m * V * dR - m * W * dQ) / m               # -m V dR + m W dQ + m dU = F_x = -x
    dV = (-y - m * U * dR + m * W * dP) / m               # m U dR - m W dP + m dV = F_y = -y
    dW = (-z + m * U * dQ - m * V * dP) / m               # -m U dQ + m V dP + m dW = F_z = -z
    dphi = P + Q * math.sin(phi) * math.tan(theta) + R * math.cos(phi) * math.tan(theta)
    dtheta = Q * math.cos(phi) - R * math.sin(phi)
    dpsi = (Q * math.sin(phi) + R * math.cos(phi)) / math.cos(theta)
    return [dphi, dtheta, dpsi, dP, dQ, dR, U, V, W, dU, dV, dW]


def ref_quad(t, p):
    y = integrate(quad_rhs, [p.get(k, 0.0) for k in QUAD_STATES], t)
    out = dict(zip(QUAD_STATES, y))
    out.update({"F_x": -out["x"], "M_z": -out["R"] - out["psi"]})
    return out


def ref_simplify_diff_state(t, p):
    # _x = 3 y, der(_x) = 1, _x(0) = 0
    return {"_x": t, "y": t / 3}


def ref_simplify_if_else(t, p):
    tmp = 2.0 if p.get("b", True) else 3.0
    return {"_tmp": const(t, tmp), "y": const(t, 1.0 + tmp)}


def ref_simplify_vector(t, p):
    y = integrate(lambda _, s: [s[0], s[1]], [p.get("x[1]", 0.0), p.get("x[2]", 0.0)], t)
    return {"x[1]": y[0], "x[2]": y[1], "y[1]": y[0], "y[2]": y[1]}


def ref_spring(t, p):
    c, k = 0.1, 2.0
    y = integrate(lambda _, s: [s[1], -k * s[0] - c * s[1]], [p.get("x", 0.0), p.get("v_x", 0.0)], t)
    return {"x": y[0], "v_x": y[1]}


def ref_unspecified(t, p):
    x = [[88.3224, 281.642, 143.011], [58.8183, -24.9845, 0.0], [-1.45483, 0.0, 0.0]]
    y = [[1, 2], [3, 4], [5, 6]]
    out = {f"a.x[{i + 1},{j + 1}]": const(t, v) for i, r in enumerate(x) for j, v in enumerate(r)}
    out.update({f"a.y[{i + 1},{j + 1}]": const(t, v) for i, r in enumerate(y) for j, v in enumerate(r)})
    return out


# (file, kind, stop time, reference, runs: a list of start-value dicts, note)
CASES = [
    ("Aircraft", "algebraic", 1, ref_bias, [{"u": 2.5, "b": 0.3}],
     "moc compiles the file's last model, Bias; model Aircraft itself is rejected (connect() of plain input/output Reals)"),
    ("Alias", "closed form", 2, ref_alias, [{"w": 1.5}], ""),
    ("Array3D", "fixture", 1, ref_array3d, [{}], "parameters only (array literal parsing)"),
    ("ArrayExpand", "fixture", 1, ref_array_expand, [{}], "parameters only (fill, array literals)"),
    ("BouncingBall", "solve_ivp + events", 20, bouncing_ball, [{}], "13 impacts in 20 s"),
    ("BuiltinFunctions", "closed form", 10, ref_builtin, [{"x": 0.3}], ""),
    ("ConflictingAliasStart", "solve_ivp", 1, ref_conflicting_alias, [{"p1": 0.0}, {"p1": 0.5}],
     "fixture (alias start conflict); p1 has no value, moc uses 0"),
    ("CustomUnits", "fixture", 1, ref_custom_units, [{}], "model A, a parameter only"),
    ("DuplicateState", "closed form", 2, ref_duplicate_state, [{}], ""),
    ("Exponential", "solve_ivp", 5, ref_exponential, [{"u": 0.0}, {"u": 2.0}], "constant input u"),
    ("ExtendsModification", "closed form", 1, ref_extends_modification, [{}, {"e.V": 1000.0}],
     "fixture (extends modification); der(V) = 0"),
    ("ExtendsOrder", "fixture", 1, ref_extends_order, [{}], "model P.M; the redeclared AT must be M.B.BT"),
    ("IfElse", "algebraic", 1, ref_if_else, [{"x": -1.0}, {"x": 0.5}, {"x": 1.5}, {"x": 3.0}], "one run per input value"),
    ("Inheritance", "solve_ivp", 3, ref_inheritance, [{}, {"x": 2.0}], "model Sub"),
    ("InlineAssignment", "fixture", 1, ref_inline_assignment, [{"y": 4.0}], "input with a binding equation"),
    ("IterativeSimplification", "closed form", 2, ref_iterative, [{}], "fixture (alias elimination)"),
    ("IterativeSimplificationLarge", "fsolve + closed form", 2, ref_iterative_large, [{}, {"P": 800.0, "Q": 300.0, "R": 200.0}],
     "fixture; 64 algebraic unknowns solved by fsolve on the transcribed equations"),
    ("ModificationTypo", "fixture", 1, ref_modification_typo, [{}], "model Good2"),
    ("NegativeAlias", "solve_ivp", 0.25, ref_negative_alias, [{}, {"x": 1.5}], "fixture (negated alias); within min/max"),
    ("NestedForLoop", "fixture", 1, ref_nested_for, [{}], "x[i,j] = i + j"),
    ("ParameterScope", "closed form", 2, ref_parameter_scope, [{}, {"p": 2.5}], "model ScopeTest"),
    ("Quad", "solve_ivp", 10, ref_quad, [{}, {"phi": 0.1, "theta": 0.2, "psi": 0.3, "P": 0.1, "Q": -0.2, "R": 0.3,
                                             "x": 1.0, "y": -1.0, "z": 0.5, "U": 0.1, "V": 0.2, "W": -0.1}], ""),
    ("SimplifyDifferentiatedState", "closed form", 2, ref_simplify_diff_state, [{}], ""),
    ("SimplifyIfElse", "fixture", 1, ref_simplify_if_else, [{}, {"b": False}], "if on a Boolean parameter"),
    ("SimplifyVector", "solve_ivp", 1, ref_simplify_vector, [{}, {"x[1]": 1.0, "x[2]": -2.0}], ""),
    ("Spring", "solve_ivp", 10, ref_spring, [{}, {"x": 1.0}], ""),
    ("UnspecifiedDimensions", "fixture", 1, ref_unspecified, [{}], "model B, parameters only"),
]


def compare(fmu, stop, ref, start, interval):
    t = np.linspace(0.0, stop, int(round(stop / interval)) + 1)
    expected = ref(t, start)
    r = fmpy.simulate_fmu(fmu, fmi_type="CoSimulation", stop_time=stop, output_interval=interval,
                          relative_tolerance=1e-10, start_values=start, output=list(expected))
    assert len(r["time"]) == len(t) and np.allclose(r["time"], t, atol=1e-12), "unexpected output grid"
    worst_abs, worst = 0.0, (0.0, None, None, None, None)
    for name, want in expected.items():
        got = np.asarray(r[name], dtype=float)
        diff = np.abs(got - want)
        scaled = diff / np.maximum(1.0, np.abs(want))
        worst_abs = max(worst_abs, float(diff.max()))
        k = int(scaled.argmax())
        if scaled[k] >= worst[0]:
            worst = (float(scaled[k]), name, float(t[k]), float(got[k]), float(want[k]))
    return len(expected), worst_abs, worst


def main():
    models, moc = sys.argv[1], sys.argv[2]
    out = tempfile.mkdtemp()
    failures = 0
    print("| model | states | run (start values) | variables compared | reference | max abs error | max error (rel. if |ref| > 1) | result |")
    print("|---|---|---|---|---|---|---|---|")
    for name, kind, stop, ref, runs, note in CASES:
        src, fmu = os.path.join(models, name + ".mo"), os.path.join(out, name + ".fmu")
        check = subprocess.run([moc, "check", src], capture_output=True, text=True).stdout.strip()
        states = check.split(": ")[1].split(" states")[0] if " states" in check else "?"
        build = subprocess.run([moc, "build", "-q", src, "-o", fmu], capture_output=True, text=True)
        if build.returncode != 0:
            print(f"| {name} | {states} | — | — | — | — | — | moc build failed: {build.stderr.splitlines()[0]} |")
            failures += 1
            continue
        for start in runs:
            given = ", ".join(f"{k} = {v}" for k, v in start.items()) or "defaults"
            try:
                n, worst_abs, (err, var, t, got, want) = compare(fmu, stop, ref, start, 0.005 if name == "BouncingBall" else 0.01)
            except fmpy.fmi1.FMICallException as e:
                print(f"| {name} | {states} | {given} | — | {kind} | — | — | FAIL: {e} |")
                failures += 1
                continue
            ok = err <= TOL
            failures += not ok
            print(f"| {name} | {states} | {given} | {n} | {kind} | {worst_abs:.1e} | {err:.1e} | {'PASS' if ok else 'FAIL'} |")
            if not ok:
                print(f"    worst: {var} at t = {t}: moc {got!r}, reference {want!r}")
        if note:
            print(f"    ({name}: {note})")
    # ModificationTypo.mo's Wrong1 and Wrong2 modify an element that does not exist (`c.x`,
    # `b(x = 3)`; the variable is `X`), which Modelica makes an error (spec 7.2).
    typo = os.path.join(models, "ModificationTypo.mo")
    for model in ["Wrong1", "Wrong2"]:
        r = subprocess.run([moc, "check", "--model", model, typo], capture_output=True, text=True)
        first = (r.stderr.splitlines() or r.stdout.splitlines() or [""])[0]
        print(f"ModificationTypo.mo, model {model}: moc check exit {r.returncode}: {first}")
    print(f"\n{failures} run(s) over the tolerance {TOL}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
