# The API of the package pmbc (python/pmbc/__init__.py and the extension _pmbc). docs/python.md
from os import PathLike
from typing import Any, Literal, Mapping, Sequence

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]

__version__: str
__revision__: str  # the code revision it was built from (git describe), "unknown" outside git
BUILTIN_SCENARIOS: tuple[str, str, str]

class InputError(ValueError):
    """A bad input, with the command line's message (its exit code 2)."""

class EngineFailure(RuntimeError):
    """A run failed numerically (exit code 1)."""
    time_s: float                 # plant time reached [s]
    sample: int                   # the failing sample (0 = the first)
    flag_name: str                # e.g. "IDA_CONV_FAIL", "NEWTON_MAX_PASSES"
    state: dict[str, Any]         # the vessels and the pH at time_s
    info: dict[str, Any]          # the summary's "failure"
    result: RunResult | ReplayResult  # the passes before the failure

# --- chemistry ------------------------------------------------------------------------------
def speciate(weak_acid: ArrayLike, strong_acid: ArrayLike, salt: ArrayLike, base: ArrayLike,
             dg: ArrayLike = 5000.0, temperature: ArrayLike = 298.0, *,
             solver: Literal["robust", "thesis"] = "robust",
             allow_extrapolation: bool = False) -> dict[str, Any]:
    """Equilibrium [W89 Eqs 3.4.1-3.4.3]: {ph, hydrogen, x, delta, iterations, converged},
    numbers for numbers, arrays of the broadcast shape for arrays."""
def titrate(*, weak_acid: float = 0.05, strong_acid: float = 0.0055, salt: float = 0.005,
            dg: float = 5000.0, temperature: float = 298.0, base_min: float = 0.0,
            base_max: float = 0.1, points: int = 201,
            allow_extrapolation: bool = False) -> dict[str, Array]:
    """Titration curve with strong base: {base_mol_per_l, ph, gain} [W89 Fig. 2.3]."""
def water_ion_product(temperature: ArrayLike) -> Any:
    """Kw(T) [(mol/L)^2], T [K] [W89 App. A]."""
def dissociation_constant(dg: ArrayLike, temperature: ArrayLike) -> Any:
    """Ka = exp(-dG/(R T)) [mol/L]."""

# --- scenarios and runs ----------------------------------------------------------------------
class Scenario:
    """Every setting of a run: a built-in name, a .toml file, a dict or a Scenario, with
    overrides as keywords (section__key=value, or a unique bare key name)."""
    def __init__(self, source: str | PathLike[str] | Mapping[str, Any] | Scenario = "step",
                 overrides: Mapping[str, Any] | None = None, **keys: Any) -> None: ...
    def set(self, key: str, value: Any, where: str | None = None) -> Scenario: ...
    def with_(self, overrides: Mapping[str, Any] | None = None, **keys: Any) -> Scenario: ...
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    def settings(self) -> dict[str, dict[str, Any]]: ...
    def validate(self) -> None: ...

class RunResult:
    columns: dict[str, Array]     # every run-CSV column (docs/cli.md), file order
    summary: dict[str, Any]       # the JSON summary of `pmbc run --summary`
    inputs: RecordedInputs | None
    wall_time_s: float
    plant_time_s: float
    def __getitem__(self, column: str) -> Array: ...
    def to_pandas(self) -> Any: ...

def run(scenario: Scenario | str | PathLike[str] | Mapping[str, Any] = "step", *,
        record_inputs: bool = False, **keys: Any) -> RunResult:
    """One closed loop, as `pmbc run`; raises EngineFailure (its .result: the passes before)."""

class RecordedInputs:
    @staticmethod
    def load(path: str | PathLike[str]) -> RecordedInputs: ...
    def save(self, path: str | PathLike[str]) -> None: ...
    @property
    def csv(self) -> str: ...
    @property
    def columns(self) -> dict[str, Array]: ...
    def __len__(self) -> int: ...

class ReplayResult:
    columns: dict[str, Array]     # `pmbc replay --out`'s columns
    summary: dict[str, Any]
    def __getitem__(self, column: str) -> Array: ...
    def to_pandas(self) -> Any: ...

def replay(inputs: RecordedInputs, *, engine: Literal["thesis", "exact", "ida"] = "thesis",
           substeps: int = 1) -> ReplayResult: ...

# --- estimation ------------------------------------------------------------------------------
def estimate(ph: ArrayLike, base: ArrayLike, temperature: ArrayLike = 298.0,
             dilution: ArrayLike = 1.0, weight: ArrayLike = 1.0, *,
             residual: Literal["ph", "inverted"] = "ph",
             loss: Literal["trivial", "huber", "cauchy"] = "trivial", loss_scale: float = 1.0,
             ph_sd: float = 0.0785584,
             covariance: Literal["raw", "residual-variance", "propagated", "sandwich"] | None = None,
             start: Literal["closed-form", "given"] = "closed-form",
             given_start: tuple[float, float] = (0.0555, 4750.0)) -> dict[str, Any]:
    """Ceres fit of (Af, dGf) to readings: {af, dgf, status, usable, covariance (2x2), af_se,
    dgf_se, cost, initial_cost, iterations, points, temperature_k, start, termination, message}."""
def adapt_par(ph: ArrayLike, base: ArrayLike, *, influent_temperature: ArrayLike = 298.0,
              effluent_temperature: ArrayLike = 298.0, wastewater_flow: ArrayLike = 2.0,
              base_flow: ArrayLike = 1.11, split: ArrayLike = 0.6,
              start: tuple[float, float] = (0.0555, 4750.0),
              weights: tuple[float, float, float] = (0.333333, 0.333333, 0.333333),
              chain: bool = False) -> dict[str, Array]:
    """The thesis's AdaptPar on (..., 3) readings: {af, dgf, iterations, converged,
    exgrt_clamped, covariance (..., 2, 2), af_se, dgf_se}."""

# --- studies and statistics ------------------------------------------------------------------
class StudyResults:
    @property
    def columns(self) -> dict[str, npt.NDArray[Any]]: ...
    def dump(self) -> str: ...
    def study(self) -> dict[str, Any] | None: ...
    def summaries(self) -> dict[str, dict[str, Any] | None]: ...
    def to_pandas(self) -> Any: ...

def run_study(study: str | PathLike[str], *, db: str | PathLike[str] = ":memory:", jobs: int = 1,
              retry_failed: bool = False, allow_mixed_revisions: bool = False) -> StudyResults:
    """`pmbc batch STUDY --db DB --jobs N`: runs the cases not yet in db; returns the db.
    A db holding another code revision's results is refused unless allow_mixed_revisions."""
def read_results(db: str | PathLike[str]) -> StudyResults: ...
def describe(x: ArrayLike, level: float = 0.95) -> dict[str, float]:
    """{n, mean, sd, half_width, low, high}: the report's statistics."""
def student_t_quantile(p: float, df: float) -> float: ...
def student_t_cdf(t: float, df: float) -> float: ...
