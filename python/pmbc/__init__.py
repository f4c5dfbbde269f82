"""pmbc from Python: the wastewater pH simulator and controller of W89 (G. L. Williams, 1989).

Speciation and titration of the thesis's chemistry over numpy arrays, closed-loop runs of
any scenario on any engine and controller, recorded inputs and their replay, the
estimators of the fictitious acid, studies into a results db and the report's statistics.
Every call builds its own state, so runs in two threads do not interfere; the GIL is
released while they compute. Errors: InputError (a ValueError) with the command line's
message, EngineFailure (a RuntimeError) with the time and the state. docs/python.md.

    import pmbc
    r = pmbc.run(pmbc.Scenario("regulatory", engine="exact"))
    r["ph_out"], r.summary["iae"]
"""

from __future__ import annotations

import json as _json
import math as _math
import os as _os

from ._pmbc import (  # noqa: F401
    EngineFailure,
    InputError,
    RecordedInputs,
    ReplayResult,
    RunResult,
    StudyResults,
    __revision__,
    __version__,
    adapt_par,
    describe,
    dissociation_constant,
    estimate,
    read_results,
    replay,
    run_study,
    speciate,
    student_t_cdf,
    student_t_quantile,
    titrate,
    water_ion_product,
)
from . import _pmbc

__all__ = [
    "EngineFailure", "InputError", "RecordedInputs", "ReplayResult", "RunResult", "Scenario",
    "StudyResults", "adapt_par", "describe", "dissociation_constant", "estimate",
    "read_results", "replay", "run", "run_study", "speciate", "student_t_cdf",
    "student_t_quantile", "titrate", "water_ion_product", "BUILTIN_SCENARIOS",
]

#: The built-in scenarios (W89 6.1, 6.2, 6.3).
BUILTIN_SCENARIOS = ("regulatory", "step", "ramp")


def _toml_value(value, where: str) -> str:
    """A Python value as TOML text: bool, int, float, str, or a sequence of them."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if _math.isnan(value):
            return "nan"
        if _math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return _json.dumps(value)
    if hasattr(value, "tolist"):  # numpy scalars and arrays
        return _toml_value(value.tolist(), where)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v, where) for v in value) + "]"
    raise InputError(f"{where}: {value!r} is not a scenario value (bool, number, string or list)")


def _toml_document(settings: dict) -> str:
    """{section: {key: value}} (or {"section.key": value}) as the text of a scenario file."""
    sections: dict[str, dict] = {}
    for name, value in settings.items():
        if isinstance(value, dict):
            sections.setdefault(name, {}).update(value)
        elif "." in name:
            section, key = name.split(".", 1)
            sections.setdefault(section, {})[key] = value
        else:
            raise InputError(f"'{name}': give {{section: {{key: value}}}} or 'section.key'")
    lines = []
    for section, keys in sections.items():
        lines.append(f"[{section}]")
        for key, value in keys.items():
            lines.append(f"{key} = {_toml_value(value, section + '.' + key)}")
    return "\n".join(lines) + "\n"


class Scenario:
    """Every setting of one closed-loop run (docs/scenarios.md).

    ``source`` is a built-in name (regulatory, step, ramp), a scenario file (.toml), a dict
    ``{section: {key: value}}`` or ``{"section.key": value}`` (read as a scenario file), or
    another Scenario. Keyword arguments override keys after it, as the flags of
    ``pmbc run`` do: ``section__key=value`` (``run__engine="exact"``), or a key's bare name
    when only one section has it (``engine="exact"``, ``seed=137``, ``fixed=0.7``); a dict
    ``overrides={"split.fixed": 0.7}`` takes dotted keys. Errors: InputError with the
    command line's message.
    """

    def __init__(self, source="step", overrides: dict | None = None, **keys):
        if isinstance(source, Scenario):
            self._impl = source._impl.copy()
        elif isinstance(source, dict):
            self._impl = _pmbc._Scenario.toml(_toml_document(source), "<dict>")
        elif isinstance(source, (str, _os.PathLike)):
            source = _os.fspath(source)
            if source in BUILTIN_SCENARIOS:
                self._impl = _pmbc._Scenario.builtin(source)
            else:
                self._impl = _pmbc._Scenario.file(source)
        else:
            raise InputError(f"scenario: {source!r} is not a built-in name, a file or a dict")
        for dotted, value in (overrides or {}).items():
            self.set(dotted, value)
        for name, value in keys.items():
            self.set(self._resolve(name), value, where=name)

    def _resolve(self, name: str) -> str:
        if "__" in name:
            return name.replace("__", ".", 1)
        settings = self._impl.settings()
        sections = [s for s, keys in settings.items() if name in keys]
        if len(sections) == 1:
            return f"{sections[0]}.{name}"
        if not sections:
            raise InputError(f"{name}: no scenario key has this name (see docs/scenarios.md; "
                             "write section__key)")
        raise InputError(f"{name}: ambiguous, a key of " + ", ".join(sections) +
                         f"; write section__{name}")

    def set(self, key: str, value, where: str | None = None) -> "Scenario":
        """Sets one key "section.key" to a Python value, with a file's checks; returns self."""
        self._impl.set(key, _toml_value(value, where or key), where or key)
        return self

    def with_(self, overrides: dict | None = None, **keys) -> "Scenario":
        """A copy with some keys changed (as the constructor's overrides)."""
        return Scenario(self, overrides, **keys)

    @property
    def name(self) -> str:
        """The scenario's name (run.name)."""
        return self._impl.name

    @property
    def source(self) -> str:
        """Where it came from: the built-in name, the file, or "<dict>" (the summary's scenario_source)."""
        return self._impl.source

    @source.setter
    def source(self, value: str) -> None:
        self._impl.source = value

    def settings(self) -> dict:
        """Every setting, {section: {key: value}}: the summary's "settings"."""
        return self._impl.settings()

    def validate(self) -> None:
        """Raises InputError when the settings cannot run together."""
        self._impl.validate()

    def __repr__(self) -> str:
        return f"pmbc.Scenario({self.source!r}, name={self.name!r})"


def run(scenario="step", *, record_inputs: bool = False, **keys) -> RunResult:
    """Runs one closed loop, as ``pmbc run``: ``scenario`` is a Scenario or what Scenario()
    takes, with ``keys`` as its overrides. The result has every run-CSV column as an array
    (``result.columns``, ``result["ph_out"]``, ``result.to_pandas()``), the summary as a dict
    and, with record_inputs, the mixers' inputs for replay(). A numerical failure raises
    EngineFailure, whose ``result`` holds the passes before it. The GIL is released."""
    if not isinstance(scenario, Scenario) or keys:
        scenario = Scenario(scenario, **keys)
    return _pmbc._run(scenario._impl, record_inputs)
