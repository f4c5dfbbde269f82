#!/usr/bin/env python3
"""The Python module's speed (issue 25): the per-call overhead of one speciation, a million
vectorised speciations of the thesis's chemistry, and a base-case run from Python against the
same run's time in C++ (`pmbc run --timing`'s wall_time_s).

    PYTHONPATH=build/python /usr/bin/python3 benchmarks/python_speed.py [--pmbc build/app/pmbc]
"""
import argparse
import json
import pathlib
import subprocess
import tempfile
import time
import timeit

import numpy as np

import pmbc


def best(f, repeat, number):
    return min(timeit.repeat(f, repeat=repeat, number=number)) / number


def main():
    here = pathlib.Path(__file__).resolve().parents[1]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pmbc", default=str(here / "build" / "app" / "pmbc"))
    ap.add_argument("--runs", type=int, default=5, help="repeats of the base-case run")
    args = ap.parse_args()

    one = best(lambda: pmbc.speciate(0.05, 0.0055, 0.005, 0.02, 5000.0, 298.0), 5, 20000)
    print(f"one speciation from Python (numbers in, dict out): {one * 1e6:.2f} us per call (aim <= 10 us)")

    base = np.linspace(0.0, 0.1, 1_000_000)
    million = best(lambda: pmbc.speciate(0.05, 0.0055, 0.005, base, 5000.0, 298.0), 3, 1)
    print(f"a million vectorised speciations (thesis's chemistry, base 0-0.1 mol/L): {million:.3f} s (aim < 1 s)")

    # The base case (regulatory, W89 6.1) on the thesis engine, from Python and from C++.
    py_times, py_loop_times = [], []
    for _ in range(args.runs):
        start = time.perf_counter()
        r = pmbc.run("regulatory")
        py_times.append(time.perf_counter() - start)
        py_loop_times.append(r.wall_time_s)
    cpp_times = []
    with tempfile.TemporaryDirectory() as tmp:
        summary = pathlib.Path(tmp) / "s.json"
        for _ in range(args.runs):
            subprocess.run([args.pmbc, "run", "--scenario", "regulatory", "--timing", "--summary",
                            str(summary)], check=True, capture_output=True)
            cpp_times.append(json.loads(summary.read_text())["wall_time_s"])
    py_best, cpp_best = min(py_times), min(cpp_times)
    print(f"base-case run (regulatory, thesis engine, 8999 passes): Python {py_best * 1e3:.2f} ms "
          f"(pmbc.run, arrays and summary included; in-loop {min(py_loop_times) * 1e3:.2f} ms), "
          f"C++ {cpp_best * 1e3:.2f} ms (pmbc run --timing wall_time_s): "
          f"{100.0 * (py_best / cpp_best - 1.0):+.1f} % (aim within 10 %); best of {args.runs}")


if __name__ == "__main__":
    main()
