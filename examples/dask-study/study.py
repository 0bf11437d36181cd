#!/usr/bin/env python3
"""A TractorEngine.fmu study on Dask: the same points, calls and formulas as `studies doe`.

    python study.py --points points.csv --out results.csv --fmu TractorEngine.fmu \\
        [--settle 30] [--step 1e-3] [--scheduler tcp://host:8786] [--workers N]

Reads the points CSV (header = FMU variable names, one row per point, `#` comment lines),
sends each point as one task to a Dask worker, which runs the FMU through fmpy's FMU2Slave and
reads the steady-state response, gathers the results in input order and writes the input
columns plus amplitude_y_d, phase_y_d, amplitude_F_d, phase_F_d.

Each point makes the calls of tools/studies/src/doe.rs, in the same order with the same
numbers: instantiate (Co-Simulation, logging off); setupExperiment (no tolerance, start 0, no
stop time); enterInitializationMode; one setReal with the point's values;
exitInitializationMode; doStep(t_k, h) for k = 0 .. n-1 with t_k = k*h exactly (a Python int
times a float: the same double as Rust's `(k as f64)*h`, never a running sum) and
n = round(settle/h) rounding halves up, as Rust's f64::round does for positive numbers; then
with Omega = k*omega (the FMU's Integer k and Real omega):

    amplitude = sqrt(x*x + v*v),  phase = wrap(atan2(x, v) - k*theta),  v = xdot/Omega

for x = -y_d_ddot/(Omega*Omega) (the oscillating part of y_d, from the FMU's der(y_d_dot), without
the static deflection of a reaction moment M_res; xdot = y_d_dot) and x = F_d (xdot from getRealOutputDerivatives, order 1), wrap
into (-pi, pi] as Rust's rem_euclid does. Same FMU binary, same calls: the same bits, and the
CSV is written as Rust's `{}` writes numbers (shortest round-trip digits, no exponent), so the
two result files are the same text.

The FMU reaches the workers as bytes: the client reads the file and scatters it to every
worker (client.scatter(..., broadcast=True)); a worker unpacks it once per machine into
<tmp>/dask-study-<sha256 prefix>/ and reuses it for every later task. So workers need fmpy and
the FMU's platform (linux64 for this build), not a shared file system.

--scheduler connects to a running cluster (`dask scheduler`, `dask worker tcp://host:8786`);
without it a LocalCluster is started with one single-threaded worker process per core
(--workers to choose). Bad input is reported as FILE:LINE: what is wrong, before any cluster
is started; on any error nothing is written and the exit status is 1.
"""

import argparse
import hashlib
import io
import math
import os
import re
import sys
import tempfile
import time
import types
import zipfile
from decimal import Decimal

RESULT_COLUMNS = ["amplitude_y_d", "phase_y_d", "amplitude_F_d", "phase_F_d"]


class StudyError(Exception):
    """Bad input or settings: the message names the file and line."""


# --- the points file: the rules of tools/studies/src/doe.rs, with its messages ---------------

_NUMBER = re.compile(r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?")
_NON_FINITE = re.compile(r"[+-]?(inf|infinity|nan)", re.IGNORECASE)


def rust_display(x):
    """A float as Rust's `{}` writes it: the shortest digits that read back to the same double
    (the digits of repr), written out without an exponent; integral values without '.0'."""
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    if x == 0.0:
        return "-0" if math.copysign(1.0, x) < 0 else "0"
    text = format(Decimal(repr(x)), "f")
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return text


def _parse_number(cell):
    if cell == "":
        raise ValueError("empty cell")
    if _NUMBER.fullmatch(cell):
        value = float(cell)
        if math.isfinite(value):  # a huge exponent overflows to inf, as in Rust
            return value
        raise ValueError(f'"{cell}" is not a finite number')
    if _NON_FINITE.fullmatch(cell):
        raise ValueError(f'"{cell}" is not a finite number')
    raise ValueError(f'"{cell}" is not a number')


def parse_points(text, file):
    """(header_line, variables, [(line, values)]) of a points CSV; StudyError when malformed."""

    def error(line, message):
        return StudyError(f"{file}:{line}: {message}")

    rows = [(i + 1, line.strip()) for i, line in enumerate(text.splitlines())]
    rows = [(n, line) for n, line in rows if line and not line.startswith("#")]
    if not rows:
        raise error(1, "no header: the file is empty or holds only comments")
    header_line, header = rows[0]
    variables = []
    for i, cell in enumerate(header.split(",")):
        name = cell.strip()
        if len(name) >= 2 and name.startswith('"') and name.endswith('"'):
            name = name[1:-1]
        name = name.strip()
        if not name:
            raise error(header_line, f"column {i + 1} of the header has no name")
        if name in variables:
            raise error(header_line, f"column {i + 1}: variable {name} appears twice in the header")
        variables.append(name)
    points = []
    for line, row in rows[1:]:
        cells = [c.strip() for c in row.split(",")]
        if len(cells) != len(variables):
            raise error(line, f"expected {len(variables)} values ({', '.join(variables)}), found {len(cells)}")
        values = []
        for i, cell in enumerate(cells):
            try:
                values.append(_parse_number(cell))
            except ValueError as why:
                raise error(line, f"column {i + 1} ({variables[i]}): {why}") from None
        points.append((line, values))
    if not points:
        raise error(max(len(text.splitlines()), 1), "the study has no points: a header and no rows")
    return header_line, variables, points


def _initial(v):
    """`initial` as given or the FMI 2.0 default for the causality and variability."""
    if v.initial:
        return v.initial
    causality, variability = v.causality, v.variability or "continuous"
    if causality in ("output", "local") and variability == "constant":
        return "exact"
    if causality == "parameter" and variability in ("fixed", "tunable"):
        return "exact"
    if causality in ("calculatedParameter", "local") and variability in ("fixed", "tunable"):
        return "calculated"
    if causality in ("output", "local"):
        return "calculated"
    return None


def _settable_real(v):
    return v.type == "Real" and (
        v.causality == "input" or ((v.variability or "continuous") != "constant" and _initial(v) == "exact")
    )


def check_variables(variables, md, file, header_line):
    """Value references of the columns; StudyError unless each is a Real input or a parameter
    with initial="exact"."""
    by_name = {v.name: v for v in md.modelVariables}
    references = []
    for i, name in enumerate(variables):
        column = i + 1
        v = by_name.get(name)
        if v is None:
            settable = ", ".join(x.name for x in md.modelVariables if _settable_real(x))
            raise StudyError(
                f"{file}:{header_line}: column {column}: unknown variable {name}: {md.modelName} has no "
                f"variable of that name (its settable Real variables: {settable})"
            )
        if v.type != "Real":
            raise StudyError(
                f"{file}:{header_line}: column {column}: {name} is an {v.type} variable; a study sets Real "
                "parameters and inputs"
            )
        if not _settable_real(v):
            raise StudyError(
                f"{file}:{header_line}: column {column}: {name} cannot be set (causality {v.causality}, "
                f"variability {v.variability or 'continuous'}); a study sets Real inputs and parameters "
                'with initial="exact"'
            )
        references.append(v.valueReference)
    return references


def step_count(settle, step):
    """n = round(settle/step), halves up (Rust's f64::round for positive numbers)."""
    if not (math.isfinite(settle) and settle > 0.0):
        raise StudyError(f"the settle time must be a positive number of seconds, not {rust_display(settle)}")
    if not (math.isfinite(step) and step > 0.0):
        raise StudyError(f"the step must be a positive number of seconds, not {rust_display(step)}")
    ratio = settle / step
    n = math.floor(ratio)
    if ratio - n >= 0.5:  # exact: the fraction of a double is a double
        n += 1
    if n < 1:
        raise StudyError(
            f"the settle time {rust_display(settle)} s is shorter than half a step of {rust_display(step)} s"
        )
    if n > 1e12:
        raise StudyError(f"{n} steps of {rust_display(step)} s for a settle time of {rust_display(settle)} s are too many")
    return n


def to_csv(variables, points, outcomes):
    lines = [",".join(variables + RESULT_COLUMNS)]
    for (_, values), outcome in zip(points, outcomes):
        lines.append(",".join(rust_display(v) for v in list(values) + list(outcome)))
    return "\n".join(lines) + "\n"


# --- on the worker ----------------------------------------------------------------------------


def _process_cache():
    """A dict that lives as long as the worker process. (Functions of a script's __main__ travel
    to the workers by value, and their module globals do not persist between tasks.)"""
    module = sys.modules.get("_dask_study_cache")
    if module is None:
        module = types.ModuleType("_dask_study_cache")
        module.entries = {}
        sys.modules["_dask_study_cache"] = module
    return module.entries


def _unpacked_fmu(fmu_bytes, digest, model_identifier):
    """The FMU unpacked once per machine (and kept loaded once per process); returns the folder."""
    import ctypes

    from fmpy import platform, sharedLibraryExtension

    cache = _process_cache()
    if digest in cache:
        return cache[digest][0]
    folder = os.path.join(tempfile.gettempdir(), f"dask-study-{digest[:16]}")
    if not os.path.isfile(os.path.join(folder, "modelDescription.xml")):
        staging = tempfile.mkdtemp(prefix=f"dask-study-{digest[:16]}-", dir=tempfile.gettempdir())
        with zipfile.ZipFile(io.BytesIO(fmu_bytes)) as archive:
            archive.extractall(staging)
        try:
            os.rename(staging, folder)  # atomic; another process may have been first
        except OSError:
            import shutil

            shutil.rmtree(staging, ignore_errors=True)
    # Holding the library keeps it loaded between tasks (fmpy unloads it when an instance is freed).
    library = ctypes.CDLL(os.path.join(folder, "binaries", platform, model_identifier + sharedLibraryExtension))
    cache[digest] = (folder, library)
    return folder


def _wrap(angle):
    """The angle in (-pi, pi], as tools/studies/src/lib.rs wraps it (f64::rem_euclid = fmod,
    plus the modulus when negative)."""
    tau = 2.0 * math.pi
    a = math.fmod(angle, tau)
    if a < 0.0:
        a = a + tau
    return a - tau if a > math.pi else a


def _harmonic(x, x_dot, frequency, k_theta):
    v = x_dot / frequency
    return math.sqrt(x * x + v * v), _wrap(math.atan2(x, v) - k_theta)


def run_point(index, file, line, values, job, fmu_bytes):
    """One point in an FMU instance of its own; returns (amplitude_y_d, phase_y_d,
    amplitude_F_d, phase_F_d)."""
    from fmpy.fmi2 import FMU2Slave

    try:
        folder = _unpacked_fmu(fmu_bytes, job["digest"], job["model_identifier"])
        fmu = FMU2Slave(
            guid=job["guid"],
            unzipDirectory=folder,
            modelIdentifier=job["model_identifier"],
            instanceName=f"doe-{index}",
        )
        fmu.instantiate(visible=False, loggingOn=False)
        try:
            fmu.setupExperiment(tolerance=None, startTime=0.0, stopTime=None)
            fmu.enterInitializationMode()
            fmu.setReal(job["references"], values)
            fmu.exitInitializationMode()
            h = job["step"]
            for k in range(job["steps"]):
                fmu.doStep(k * h, h)
            omega = fmu.getReal([job["omega"]])[0]
            k = fmu.getInteger([job["k"]])[0]
            y_d_ddot, y_d_dot, theta, f_d = fmu.getReal(job["state"])
            f_d_dot = fmu.getRealOutputDerivatives([job["F_d"]], [1])[0]
            fmu.terminate()
        finally:
            fmu.freeInstance()
    except Exception as e:  # name the point
        raise RuntimeError(f"{file}:{line}: the point failed: {e}") from e
    k = float(k)
    frequency = k * omega
    amplitude_y_d, phase_y_d = _harmonic(-y_d_ddot / (frequency * frequency), y_d_dot, frequency, k * theta)
    amplitude_f_d, phase_f_d = _harmonic(f_d, f_d_dot, frequency, k * theta)
    return amplitude_y_d, phase_y_d, amplitude_f_d, phase_f_d


# --- on the client ----------------------------------------------------------------------------


def prepare(points_path, fmu_path, settle, step):
    """Everything checked before a cluster is touched: (variables, points, job, fmu bytes)."""
    from fmpy import read_model_description

    steps = step_count(settle, step)
    try:
        with open(points_path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise StudyError(f"{points_path}: {e.strerror or e}") from None
    header_line, variables, points = parse_points(text, points_path)
    try:
        with open(fmu_path, "rb") as f:
            fmu_bytes = f.read()
        md = read_model_description(fmu_path)
    except Exception as e:
        raise StudyError(f"opening {fmu_path}: {e}") from None
    if md.coSimulation is None:
        raise StudyError(f"opening {fmu_path}: {md.modelName} has no Co-Simulation interface")
    references = check_variables(variables, md, points_path, header_line)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    job = {
        "guid": md.guid,
        "model_identifier": md.coSimulation.modelIdentifier,
        "digest": hashlib.sha256(fmu_bytes).hexdigest(),
        "references": references,
        "step": step,
        "steps": steps,
        "omega": vr["omega"],
        "k": vr["k"],
        "state": [vr["der(y_d_dot)"], vr["y_d_dot"], vr["theta"], vr["F_d"]],
        "F_d": vr["F_d"],
    }
    return variables, points, job, fmu_bytes


def run_on(client, points_file, points, job, fmu_bytes, progress):
    """Submits one task per point and gathers the outcomes in input order."""
    from dask.distributed import as_completed

    fmu_future = client.scatter(fmu_bytes, broadcast=True)
    futures = [
        client.submit(run_point, i, points_file, line, values, job, fmu_future, pure=False)
        for i, (line, values) in enumerate(points)
    ]
    if progress:
        for done, _ in enumerate(as_completed(futures), start=1):
            print(f"\r{done}/{len(futures)} points", end="", file=sys.stderr, flush=True)
        print(file=sys.stderr)
    return client.gather(futures)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--points", required=True, help="points CSV (header = FMU variable names)")
    parser.add_argument("--out", required=True, help="results CSV to write")
    parser.add_argument("--fmu", required=True, help="TractorEngine.fmu")
    parser.add_argument("--settle", type=float, default=30.0, help="time simulated before reading, s (30)")
    parser.add_argument("--step", type=float, default=1e-3, help="communication step h, s (1e-3)")
    parser.add_argument("--scheduler", help="address of a running scheduler, e.g. tcp://host:8786")
    parser.add_argument("--workers", type=int, help="LocalCluster worker processes (default: one per core)")
    args = parser.parse_args(argv)
    try:
        variables, points, job, fmu_bytes = prepare(args.points, args.fmu, args.settle, args.step)
    except StudyError as e:
        print(f"study.py: {e}", file=sys.stderr)
        return 1

    from dask.distributed import Client, LocalCluster

    started = time.perf_counter()
    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
        cluster = LocalCluster(
            n_workers=args.workers or cores, threads_per_worker=1, processes=True, dashboard_address=None
        )
        client = Client(cluster)
    try:
        ready = time.perf_counter()
        try:
            outcomes = run_on(client, args.points, points, job, fmu_bytes, sys.stderr.isatty())
        except Exception as e:
            print(f"study.py: {e}", file=sys.stderr)
            return 1
        finished = time.perf_counter()
        workers = len(client.nthreads())
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    try:
        out_dir = os.path.dirname(args.out)
        if out_dir:
            os.makedirs(out_dir, exist_ok=True)
        with open(args.out, "w", encoding="utf-8", newline="") as f:
            f.write(to_csv(variables, points, outcomes))
    except OSError as e:
        print(f"study.py: {args.out}: {e.strerror or e}", file=sys.stderr)
        return 1
    print(
        f"{len(points)} points, {job['steps']} steps each, on {workers} Dask workers: "
        f"{finished - ready:.2f} s for the points ({ready - started:.2f} s to start the cluster); {args.out}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
