#!/usr/bin/env python3
"""Test of scripts/check-layers.py: the repository passes, and a tree with a crossing of every
kind (tests/layers/bad/) gives exactly the expected messages and exit code 1.

    python3 tests/layers/check_layers_test.py REPO
"""
import importlib.util
import pathlib
import subprocess
import sys

repo = pathlib.Path(sys.argv[1]).resolve()
script = repo / "scripts" / "check-layers.py"
spec = importlib.util.spec_from_file_location("check_layers", script)
check_layers = importlib.util.module_from_spec(spec)
spec.loader.exec_module(check_layers)

expected = [
    'src/batch/runner.cpp:1: batch may not include CLI11 (<CLI/CLI.hpp>): only app/ is the '
    'command line',
    'src/batch/runner.cpp:2: batch includes a header of app/ "cli_error.hpp" without its library '
    'folder: write "batch/cli_error.hpp" (src/ may not include app/)',
    'src/batch/runner.cpp:4: batch may not include reproduction ("reproduction/page.hpp"): batch '
    'may use common, chemistry, model, estimation, control, io, scenario',
    'src/io/csv.cpp:1: io may not include app/ ("app/commands.hpp")',
    'src/model/engine.cpp:3: model may not include control ("control/closed_loop.hpp"): model may '
    'use common, chemistry',
    'src/model/CMakeLists.txt:2: pmbc_model may not link pmbc_control',
]
got = check_layers.check(repo / "tests" / "layers" / "bad")
failures = 0
if got != expected:
    failures += 1
    print("the bad tree's messages differ:\n  got:")
    for g in got:
        print("    " + g)
    print("  expected:")
    for e in expected:
        print("    " + e)
bad = subprocess.run([sys.executable, str(script), str(repo / "tests" / "layers" / "bad")],
                     capture_output=True, text=True)
if bad.returncode != 1:
    failures += 1
    print(f"check-layers.py on the bad tree exited {bad.returncode}, not 1")
good = subprocess.run([sys.executable, str(script), str(repo)], capture_output=True, text=True)
if good.returncode != 0:
    failures += 1
    print("the repository crosses the dependency rule:\n" + good.stdout)
print(f"{3 - failures} passed, {failures} failed")
sys.exit(1 if failures else 0)
