"""Runs `moc check` on every test model of the Modelica Association's compliance suite
(github: modelica/Modelica-Compliance) and counts, per folder, what moc does with the models
that should pass and with those that should fail.

Each test file holds one model `within ModelicaCompliance.<folder>...;` that extends
`Icons.TestCase` and says `__ModelicaAssociation(TestCase(shouldPass = true|false))`. The script
checks it as one file: the model's `within` clause, the suite's `Icons` package (two empty
classes) and its `Util` package (the `compareReal` the tests' assertions call), then the model,
`--model <file name>`. Outcomes:

- accepted: `moc check` exits 0;
- unsupported: exits 1 with `error: unsupported: ...` (outside moc's subset);
- rejected: exits 1 with any other error;
- crash: any other exit (a panic is 101), or no answer within the timeout.

With `--simulate` (and `--sample N`: every N-th model only) an accepted model is also built (`moc build`) and simulated with fmpy
(Co-Simulation, the FMU's default experiment): one whose FMU fails while simulating (a
violated `assert`, a step the FMU refuses) counts as `run-time` instead of `accepted`, and one
that checks but does not build as a crash. It needs fmpy (the interop tests' environment has
it: `.venv-interop/bin/python`).

Usage (not part of the tests; the figures are recorded in docs/benchmarks.md):

    cargo build --release -p moc
    python3 tools/moc/scripts/compliance.py /path/to/Modelica-Compliance target/release/moc [--list wrongly-accepted|wrongly-rejected|unsupported|crash|run-time]
        [--simulate]
"""
import argparse
import collections
import os
import re
import subprocess
import sys
import tempfile

ICONS = "package Icons\n  model TestCase\n  end TestCase;\n  package TestPackage\n  end TestPackage;\nend Icons;\n"
SHOULD_PASS = re.compile(r"shouldPass\s*=\s*(true|false)")


def cases(root):
    for folder, _, files in os.walk(os.path.join(root, "ModelicaCompliance")):
        for name in sorted(files):
            if not name.endswith(".mo") or name == "package.mo":
                continue
            path = os.path.join(folder, name)
            with open(path, encoding="utf-8", errors="replace") as f:
                text = f.read()
            match = SHOULD_PASS.search(text)
            if match:
                area = os.path.relpath(path, os.path.join(root, "ModelicaCompliance")).split(os.sep)[0]
                yield area, path, name[:-3], text, match.group(1) == "true"


def without_within(text):
    return re.sub(r"^\s*within[^;]*;", "", text, count=1, flags=re.M)


UTIL = None


def simulate(moc, path, model, d):
    """Builds and simulates an accepted model: ("accepted" | "run-time" | "crash", message)."""
    import fmpy
    fmu = os.path.join(d, model + ".fmu")
    try:
        build = subprocess.run([moc, "build", path, "--model", model, "-o", fmu], capture_output=True, text=True, timeout=600)
    except subprocess.TimeoutExpired:
        return "crash", "build timeout"
    if build.returncode != 0:
        return "crash", "build failed: " + (build.stderr.strip().splitlines() or [""])[0]
    try:
        fmpy.simulate_fmu(fmu, fmi_type="CoSimulation", timeout=60)
    except Exception as e:  # fmpy raises on any FMU error status
        return "run-time", str(e).splitlines()[0] if str(e) else type(e).__name__
    return "accepted", ""


def within_clause(text):
    match = re.search(r"^\s*(within[^;]*;)", text, flags=re.M)
    return match.group(1) + "\n" if match else ""


def check(moc, model, text, timeout, simulated=False):
    text = text.lstrip("\ufeff")
    body = without_within(text)
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, model + ".mo")
        with open(path, "w", encoding="utf-8") as f:
            # The model's `within` first: imports name classes by their full names.
            f.write(within_clause(text) + ICONS + UTIL + body)
        try:
            run = subprocess.run([moc, "check", path, "--model", model], capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            return "crash", "timeout"
        if run.returncode == 0 and simulated:
            return simulate(moc, path, model, d)
    if run.returncode == 0:
        return "accepted", ""
    message = run.stderr.strip().splitlines()[0] if run.stderr.strip() else ""
    if run.returncode == 1:
        return ("unsupported" if message.startswith("error: unsupported") else "rejected"), message
    return "crash", f"exit {run.returncode}: {message}"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("suite")
    parser.add_argument("moc")
    parser.add_argument("--timeout", type=float, default=20.0)
    parser.add_argument("--list", choices=["wrongly-accepted", "wrongly-rejected", "unsupported", "crash", "run-time"])
    parser.add_argument("--simulate", action="store_true", help="build every accepted model and simulate it with fmpy")
    parser.add_argument("--sample", type=int, default=1, metavar="N", help="with --simulate: simulate every N-th test model only (all are checked)")
    args = parser.parse_args()
    global UTIL
    with open(os.path.join(args.suite, "ModelicaCompliance", "Util.mo"), encoding="utf-8") as f:
        UTIL = without_within(f.read())
    table = collections.defaultdict(collections.Counter)
    listed = []
    simulated = 0
    for k, (area, path, model, text, should_pass) in enumerate(cases(args.suite)):
        sampled = args.simulate and k % args.sample == 0
        outcome, message = check(args.moc, model, text, args.timeout, sampled)
        simulated += sampled and outcome in ("accepted", "run-time")
        table[area][(should_pass, outcome)] += 1
        wrong = {"wrongly-accepted": not should_pass and outcome == "accepted",
                 "wrongly-rejected": should_pass and outcome == "rejected",
                 "unsupported": should_pass and outcome == "unsupported",
                 "crash": outcome == "crash",
                 "run-time": outcome == "run-time"}
        if args.list and wrong[args.list]:
            listed.append(f"{os.path.relpath(path, args.suite)}: {message}")
    columns = [(True, "accepted"), (True, "unsupported"), (True, "rejected"), (False, "accepted"), (False, "unsupported"), (False, "rejected"), (None, "crash")]
    if args.simulate:
        columns = columns[:1] + [(True, "run-time")] + columns[1:4] + [(False, "run-time")] + columns[4:]
    print(f"{'folder':<14}" + "".join(f"{('pass:' if p else 'fail:' if p is False else '') + o:>18}" for p, o in columns))
    total = collections.Counter()
    for area in sorted(table):
        row = table[area]
        crash = row[(True, "crash")] + row[(False, "crash")]
        values = [row[(p, o)] for p, o in columns[:-1]] + [crash]
        total.update(dict(zip(range(len(values)), values)))
        print(f"{area:<14}" + "".join(f"{v:>18}" for v in values))
    print(f"{'all':<14}" + "".join(f"{total[i]:>18}" for i in range(len(columns))))
    if args.simulate:
        print(f"built and simulated with fmpy: {simulated} accepted models")
    for line in listed:
        print(line)


if __name__ == "__main__":
    sys.exit(main())
