"""Fixtures of the Python module's tests: the built `pmbc` and the source tree.

They run as `python3 -m pytest tests/python` with PYTHONPATH=build/python and nothing else:
the command line is found next to the module (build/app/pmbc), or from PMBC_EXE.
"""
import csv
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import pmbc

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]


def _find_pmbc() -> pathlib.Path:
    if os.environ.get("PMBC_EXE"):
        return pathlib.Path(os.environ["PMBC_EXE"])
    build = pathlib.Path(pmbc.__file__).resolve().parents[2]  # build/python/pmbc/__init__.py
    for candidate in (build / "app" / "pmbc", SOURCE_DIR / "build" / "app" / "pmbc"):
        if candidate.exists():
            return candidate
    pytest.skip("the pmbc executable was not found (set PMBC_EXE)")


@pytest.fixture(scope="session")
def source_dir() -> pathlib.Path:
    return SOURCE_DIR


@pytest.fixture(scope="session")
def pmbc_cli():
    """Runs `pmbc ARGS...` in a folder; returns the completed process (checked)."""
    exe = _find_pmbc()

    def run(*args, cwd=None, check=True):
        p = subprocess.run([str(exe), *map(str, args)], cwd=cwd, capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"pmbc {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
        return p

    return run


def read_csv_columns(path) -> dict:
    """A CSV file as {column: float64 array}, every cell parsed with float() (round trip)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: np.array([float(r[i]) for r in body]) for i, name in enumerate(header)}


def read_json(path) -> dict:
    with open(path) as f:
        return json.load(f)
