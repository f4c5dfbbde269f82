#!/usr/bin/python3
"""pmbc plot: figures in the manner of Williams (1989), chapter 6, from run CSVs and batch stores.

Run through `pmbc plot` (which finds this script and Debian's python3 with matplotlib), or
directly:  /usr/bin/python3 scripts/pmbc_plot.py RUN.csv --kind effluent --out ph.png

Kinds (thesis figures):
  effluent   true and measured effluent pH against time, with the set point (6.1, 6.7, 6.10)
  titration  process against model titration curves at chosen times (6.2, 6.8, 6.9, 6.11)
  drifts     the influent's composition drifts against time (6.3-6.6)
  blender    pH leaving the blender against the effluent pH (6.12; a run with a blender)
  split      the base split against time (6.13)
  overlay    the effluent pH of two or more runs overlaid (6.14)
  box        box plots of a study measure by setting (a batch store, RESULTS.sqlite)
Exit codes: 0 ok, 2 usage or input error (nothing is written).
"""
import argparse
import csv
import math
import os
import sqlite3
import sys
import tempfile

R = 1.987  # cal/(mol K) [W89 Eq. 4.2.1]
WIDTH_IN, HEIGHT_IN, DPI = 8.0, 5.0, 100  # every figure is 800 x 500 pixels
KINDS = ("effluent", "titration", "drifts", "blender", "split", "overlay", "box")


class InputError(Exception):
    pass


def kw(t):
    """Kw(T) [(mol/L)^2] [W89 App. A]."""
    return 10 ** -(38.42818 - 0.1305219 * t + 0.00016287 * t * t)


def ph_of(wa, sa, salt, base, ka, w):
    """pH of the rigorous chemistry of SPEC 1.1 by bisection on the charge balance in pH."""
    lo, hi = -2.0, 16.0
    for _ in range(100):
        p = 0.5 * (lo + hi)
        h = 10 ** -p
        f = h + base - sa - w / h - (ka * wa - h * salt) / (ka + h)
        lo, hi = (p, hi) if f > 0 else (lo, p)
    return 0.5 * (lo + hi)


def read_run(path, need):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise InputError(f"cannot read '{path}': {e.strerror}")
    if not rows:
        raise InputError(f"{path}: no rows; expected a `pmbc run --out` CSV")
    missing = [c for c in need if c not in rows[0]]
    if missing:
        raise InputError(f"{path}: missing column(s) {', '.join(missing)}; expected a `pmbc run --out` CSV"
                         + (" of a run with a blender (--blender)" if "ph_blend" in missing else ""))
    out = {c: [] for c in need}
    for i, r in enumerate(rows, start=2):
        for c in need:
            try:
                out[c].append(float(r[c]))
            except (TypeError, ValueError):
                raise InputError(f"{path} line {i}, column '{c}': '{r[c]}' is not a number")
    return out


def figure(plt):
    return plt.subplots(figsize=(WIDTH_IN, HEIGHT_IN), dpi=DPI)


def plot_effluent(plt, args):
    d = read_run(args.inputs[0], ["time_s", "ph_out", "ph_out_meas"])
    fig, ax = figure(plt)
    ax.plot(d["time_s"], d["ph_out_meas"], lw=0.5, color="0.7", label="measured (lag + noise)")
    ax.plot(d["time_s"], d["ph_out"], lw=1.0, color="k", label="true")
    ax.axhline(args.setpoint, color="r", lw=0.8, ls="--", label=f"set point {args.setpoint:g}")
    ax.set(xlabel="time [s]", ylabel="effluent pH", ylim=(0, 14), title=args.title or "Controlled effluent pH")
    ax.legend(loc="upper right", fontsize=8)
    return fig


def plot_titration(plt, args):
    cols = ["time_s", "weak_acid_in", "strong_acid_in", "salt_in", "dg_in", "t_in_k", "af_fict", "dg_fict"]
    d = read_run(args.inputs[0], cols)
    times = args.times or [d["time_s"][0], d["time_s"][-1]]
    fig, ax = figure(plt)
    base = [args.base_max * i / 200 for i in range(201)]
    for n, t in enumerate(times):
        i = min(range(len(d["time_s"])), key=lambda k: abs(d["time_s"][k] - t))
        T = d["t_in_k"][i]
        w = kw(T)
        ka = math.exp(-d["dg_in"][i] / (R * T))
        process = [ph_of(d["weak_acid_in"][i], d["strong_acid_in"][i], d["salt_in"][i], e, ka, w) for e in base]
        af, dgf = d["af_fict"][i], d["dg_fict"][i]
        if not (math.isfinite(af) and math.isfinite(dgf)):
            raise InputError(f"{args.inputs[0]}: the run has no fictitious acid (a PI run?)")
        kaf = math.exp(-dgf / (R * T))
        model = [ph_of(af, 0.0, 0.0, e, kaf, w) for e in base]
        c = f"C{n}"
        ax.plot(base, process, color=c, lw=1.2, label=f"process, t = {d['time_s'][i]:g} s")
        ax.plot(base, model, color=c, lw=1.2, ls="--", label=f"model (Af {af:.4g}, dGf {dgf:.4g}), t = {d['time_s'][i]:g} s")
    ax.set(xlabel="strong base added [mol/L]", ylabel="pH", ylim=(0, 14),
           title=args.title or "Process and model titration curves")
    ax.legend(loc="lower right", fontsize=7)
    return fig


def plot_drifts(plt, args):
    cols = ["time_s", "weak_acid_in", "strong_acid_in", "salt_in", "dg_in"]
    d = read_run(args.inputs[0], cols)
    fig, axes = plt.subplots(2, 2, figsize=(WIDTH_IN, HEIGHT_IN), dpi=DPI, sharex=True)
    labels = {"weak_acid_in": "weak acid [mol/L]", "strong_acid_in": "strong acid [mol/L]",
              "salt_in": "salt [mol/L]", "dg_in": "dG [cal/mol]"}
    for ax, c in zip(axes.flat, cols[1:]):
        ax.plot(d["time_s"], d[c], lw=0.8, color="k")
        ax.set_ylabel(labels[c], fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in axes[1]:
        ax.set_xlabel("time [s]")
    fig.suptitle(args.title or "Influent composition")
    fig.tight_layout()
    return fig


def plot_blender(plt, args):
    d = read_run(args.inputs[0], ["time_s", "ph_out", "ph_blend"])
    fig, ax = figure(plt)
    ax.plot(d["time_s"], d["ph_out"], lw=0.8, color="0.6", label="effluent (mixer 2)")
    ax.plot(d["time_s"], d["ph_blend"], lw=1.2, color="k", label="leaving the blender")
    ax.axhline(args.setpoint, color="r", lw=0.8, ls="--")
    ax.set(xlabel="time [s]", ylabel="pH", ylim=(0, 14), title=args.title or "Finishing blender")
    ax.legend(loc="upper right", fontsize=8)
    return fig


def plot_split(plt, args):
    d = read_run(args.inputs[0], ["time_s", "split"])
    fig, ax = figure(plt)
    ax.plot(d["time_s"], d["split"], lw=1.0, color="k")
    ax.set(xlabel="time [s]", ylabel="split (fraction of base to mixer 1)", ylim=(0.5, 0.9),
           title=args.title or "Base split")
    return fig


def plot_overlay(plt, args):
    if len(args.inputs) < 2:
        raise InputError("--kind overlay needs two or more run CSVs")
    fig, ax = figure(plt)
    labels = args.labels.split(",") if args.labels else [os.path.basename(p) for p in args.inputs]
    if len(labels) != len(args.inputs):
        raise InputError(f"--labels has {len(labels)} names for {len(args.inputs)} runs")
    for p, lab in zip(args.inputs, labels):
        d = read_run(p, ["time_s", "ph_out"])
        ax.plot(d["time_s"], d["ph_out"], lw=0.9, label=lab)
    ax.axhline(args.setpoint, color="r", lw=0.8, ls="--")
    ax.set(xlabel="time [s]", ylabel="effluent pH", ylim=(0, 14), title=args.title or "Effluent pH")
    ax.legend(loc="upper right", fontsize=8)
    return fig


def plot_box(plt, args):
    path = args.inputs[0]
    if not os.path.isfile(path):
        raise InputError(f"cannot read '{path}': no such file")
    try:
        con = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
        tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")}
    except sqlite3.DatabaseError as e:
        raise InputError(f"{path}: not an SQLite store ({e})")
    if "results" not in tables:
        raise InputError(f"{path}: no results table; expected a `pmbc batch --db` store")
    cols = [r[1] for r in con.execute("PRAGMA table_info(results)")]
    if args.measure not in cols:
        raise InputError(f"{path}: no measure '{args.measure}'; the results table has: {', '.join(cols)}")
    if not args.by or args.by not in cols:
        raise InputError(f"--by: give the axis column to group by, one of: {', '.join(cols)}")
    groups = {}
    where = " WHERE status = 'ok'" if "status" in cols else ""
    for key, value in con.execute(f'SELECT "{args.by}", "{args.measure}" FROM results{where}'):
        if value is not None:
            groups.setdefault(key, []).append(value)
    if not groups:
        raise InputError(f"{path}: no finished cases")
    keys = sorted(groups, key=lambda k: (str(type(k)), k))
    fig, ax = figure(plt)
    ax.boxplot([groups[k] for k in keys], labels=[str(k) for k in keys])
    ax.set(xlabel=args.by, ylabel=args.measure, title=args.title or f"{args.measure} by {args.by}")
    return fig


def check_paths(inputs, out):
    """The paths before the work, as pmbc's commands check them (src/io/paths.hpp): each input
    a readable regular file, the output not a folder, in a writable folder, and not one of the
    inputs (compared as files). Returns the problem's message, or None."""
    for path in inputs:
        if not os.path.exists(path):
            return f"'{path}': cannot open for reading: No such file or directory"
        if os.path.isdir(path):
            return f"'{path}' is a folder; give a file"
        if not os.path.isfile(path):
            return f"'{path}' is not a regular file (a FIFO, a device or a socket); give a file"
        if not os.access(path, os.R_OK):
            return f"'{path}': cannot open for reading: Permission denied"
    if os.path.isdir(out):
        return f"--out '{out}' is a folder; give a file name (e.g. {os.path.join(out, 'plot.png')})"
    folder = os.path.dirname(out) or "."
    if not os.path.isdir(folder):
        return f"--out '{out}': the folder '{folder}' does not exist; create it or choose another path"
    if not os.access(folder, os.W_OK | os.X_OK):
        return f"--out '{out}': the folder '{folder}' is not writable; choose another path"
    for path in inputs:
        if os.path.exists(out) and os.path.samefile(out, path):
            return (f"--out '{out}' is the same file as the input '{path}'; writing it would "
                    "overwrite the input: choose another path")
    return None


def main(argv):
    ap = argparse.ArgumentParser(prog="pmbc plot", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("inputs", nargs="+", help="run CSV(s) (pmbc run --out), or a batch store for --kind box")
    ap.add_argument("--kind", choices=KINDS, default="effluent", help="figure kind (default: effluent)")
    ap.add_argument("--out", required=True, help="PNG file to write")
    ap.add_argument("--setpoint", type=float, default=7.0, help="set point line [pH] (7)")
    ap.add_argument("--times", type=lambda s: [float(x) for x in s.split(",")],
                    help="titration: comma-separated times [s] (default: first and last row)")
    ap.add_argument("--base-max", type=float, default=0.1, help="titration: base axis end [mol/L] (0.1)")
    ap.add_argument("--labels", help="overlay: comma-separated legend names")
    ap.add_argument("--measure", default="iae", help="box: the measure (a results column, default iae)")
    ap.add_argument("--by", help="box: the axis column to group by")
    ap.add_argument("--title", help="figure title")
    args = ap.parse_args(argv)
    if not args.out.lower().endswith(".png"):
        ap.error("--out must name a .png file")
    if not (args.base_max > 0 and math.isfinite(args.base_max)):
        ap.error("--base-max must be a positive number")
    problem = check_paths(args.inputs, args.out)
    if problem:
        print(f"pmbc plot: error: {problem}", file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("pmbc plot: error: matplotlib is missing; run scripts/install-deps.sh "
              "(Debian's python3-matplotlib)", file=sys.stderr)
        return 2
    try:
        fig = globals()["plot_" + args.kind](plt, args)
    except InputError as e:
        print(f"pmbc plot: error: {e}", file=sys.stderr)
        return 2
    out_dir = os.path.dirname(os.path.abspath(args.out))
    fd, tmp = tempfile.mkstemp(suffix=".png", dir=out_dir)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=DPI, metadata={"Software": None})
        os.chmod(tmp, 0o644)
        os.replace(tmp, args.out)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
