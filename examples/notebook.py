# %% [markdown]
# # pmbc from Python: the base case, an estimator study and a titration
# A Jupyter-style script (cells marked `# %%`; VS Code and jupytext open it as a notebook).
# Run it as a script with the module of a build:
#
#     PYTHONPATH=build/python /usr/bin/python3 examples/notebook.py [--out figure.png]
#
# It runs the base case of W89 6.1, fits the fictitious acid to the run's readings with both
# estimators, titrates the thesis's wastewater, and draws the three in one figure.

# %%
import argparse

import matplotlib

matplotlib.use("Agg")  # a file, no display
import matplotlib.pyplot as plt
import numpy as np

import pmbc

parser = argparse.ArgumentParser()
parser.add_argument("--out", default="pmbc-notebook.png", help="the figure (PNG)")
args = parser.parse_args()

# %% [markdown]
# ## The base case (regulatory upsets, W89 6.1) on the exact engine

# %%
base_case = pmbc.run("regulatory", engine="exact")
c = base_case.columns
print(f"IAE {base_case.summary['iae']:.1f}, {base_case.summary['parameterization_episodes']} "
      f"parameterization episodes, {len(c['time_s'])} passes")

# %% [markdown]
# ## An estimator study: AdaptPar and Ceres on the readings the controller saw
# At every pass where the controller re-estimated, refit (Af, dGf) from the same three
# filtered readings: AdaptPar (the thesis's) reproduces the controller's model; Ceres's
# weighted least squares gives the same data's fit with its standard errors.

# %%
adapted = np.nonzero(c["adapted"])[0]
ph = np.stack([c["ph_in_filt"], c["ph_mid_filt"], c["ph_out_filt"]], -1)[adapted]
base = np.stack([np.zeros_like(c["e_mid_est"]), c["e_mid_est"], c["e_out_est"]], -1)[adapted]
thesis = pmbc.adapt_par(ph, base, influent_temperature=c["t_in_k"][adapted],
                        effluent_temperature=c["t_out_k"][adapted],
                        wastewater_flow=c["af_filt_lpm"][adapted], base_flow=c["bf_filt_lpm"][adapted],
                        split=c["split"][adapted - 1],
                        start=np.stack([c["af_fict"], c["dg_fict"]])[:, adapted[0] - 1], chain=True)
ceres_dgf, ceres_se = [], []
for k in range(len(adapted)):
    dilution = 1.0 - base[k] / 0.1  # the titrant's 0.1 mol/L dilutes the acid
    fit = pmbc.estimate(ph[k], base[k], 298.0, dilution, residual="inverted")
    ceres_dgf.append(fit["dgf"] if fit["usable"] else np.nan)
    ceres_se.append(fit["dgf_se"] if fit["usable"] else np.nan)
stats = pmbc.describe(thesis["dgf"])
print(f"{len(adapted)} re-estimations; AdaptPar's dGf: mean {stats['mean']:.0f} cal/mol "
      f"(95 % CI {stats['low']:.0f} to {stats['high']:.0f}); equal to the controller's: "
      f"{np.array_equal(thesis['dgf'], c['dg_fict'][adapted])}")

# %% [markdown]
# ## A titration of the thesis's chemistry (W89 Fig. 2.3)

# %%
curve = pmbc.titrate(points=401)
# The same curve as one vectorised speciation (titrate warm-starts point to point, so the
# two agree to the solver's tolerance, not bit for bit):
again = pmbc.speciate(0.05, 0.0055, 0.005, curve["base_mol_per_l"])["ph"]
print(f"titration: pH {curve['ph'][0]:.2f} to {curve['ph'][-1]:.2f}; "
      f"largest difference from the vectorised speciation {np.max(np.abs(again - curve['ph'])):.1e} pH")

# %%
fig, ax = plt.subplots(1, 3, figsize=(15, 4))
ax[0].plot(c["time_s"], c["ph_out"], label="effluent (true)")
ax[0].plot(c["time_s"], c["ph_out_meas"], lw=0.3, alpha=0.5, label="measured")
ax[0].axhline(7.0, color="k", lw=0.5)
ax[0].set(xlabel="time [s]", ylabel="pH", title="Base case (W89 6.1), exact engine")
ax[0].legend()
t = c["time_s"][adapted]
ax[1].plot(t, thesis["dgf"], ".", label="AdaptPar (thesis)")
ax[1].errorbar(t, ceres_dgf, yerr=ceres_se, fmt=".", ms=2, lw=0.5, label="Ceres, +- 1 se")
ax[1].set(xlabel="time [s]", ylabel="dGf [cal/mol]", title="Estimator study")
ax[1].legend()
ax[2].plot(curve["base_mol_per_l"], curve["ph"])
ax[2].set(xlabel="base [mol/L]", ylabel="pH", title="Titration of the thesis's wastewater")
fig.tight_layout()
fig.savefig(args.out, dpi=120)
print(f"figure: {args.out}")
