# %% [markdown]
# # Crash A2 from Python
#
# The fender commands as Python functions (`pip install ./crates/fender-py`, then run this file
# from the repository root, cell by cell in an editor that knows `# %%` cells, or whole with
# `python examples/python_study.py`). Each function returns the command's JSON as a dict, with
# traces as numpy arrays.

# %%
import tomllib

import numpy as np

import fender

run = fender.simulate("models/cases/A2.toml")
print(f"ΔV target {run['delta_v_target_mps']:.3f} m/s, D_max {run['max_deformation_m'] * 100:.2f} cm")

# %% [markdown]
# The crash pulse: the run's trace, one numpy array per channel (`fender simulate --trace`).

# %%
trace = run["trace"]
t_ms = trace["time_s"] * 1e3
force_kn = trace["contact_force_n"] / 1e3
peak = int(np.argmax(force_kn))
print(f"peak force {force_kn[peak]:.1f} kN at {t_ms[peak]:.1f} ms; channels: {', '.join(trace)}")
try:
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    ax.plot(trace["deformation_m"] * 100, force_kn)
    ax.set(xlabel="deformation (cm)", ylabel="force (kN)", title="A2: the bumper law as the run used it")
    plt.show()
except ImportError:
    print("(install matplotlib to plot the loop)")

# %% [markdown]
# A case as a dict: read the case file, change a key, run. Relative paths resolve from `base`.

# %%
with open("models/cases/A2.toml", "rb") as f:
    case = tomllib.load(f)
for speed in (1.0, 1.7, 2.5):
    case["bullet"]["impact_speed_mps"] = speed
    r = fender.simulate(case, base="models/cases", trace=False)
    print(f"{speed:.1f} m/s: ΔV target {r['delta_v_target_mps']:.3f} m/s, peak {r['peak_force_n'] / 1e3:.1f} kN")

# %% [markdown]
# Reconstruction from damage, with its uncertainty (the README's A2 check, fewer samples).

# %%
study = fender.uncertainty("models/cases/A2_uncertainty.toml", max_deformation=0.069, samples=2048)
dv = study["outputs"]["delta_v_target_mps"]
print(f"target ΔV 90 % band {dv['p05']:.3f} – {dv['p95']:.3f} m/s (median {dv['p50']:.3f})")

# %% [markdown]
# Bad input raises `fender.FenderError` with the command line's one line.

# %%
try:
    fender.reconstruct("models/cases/A2.toml", max_deformation=2.0)
except fender.FenderError as e:
    print(f"refused: {e}")
