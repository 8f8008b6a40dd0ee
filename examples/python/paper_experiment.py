# %% [markdown]
# # The paper experiment from Python
#
# The study's eight measurement-update combinations (configs/paper/experiment.yaml)
# on the simulated UAV+UGV scenario, run through `kestrel.run_experiment` (the
# engine's experiment runner, what `kestrel experiment` runs) for two seeds,
# then one figure: the 3D position RMS per variant, mean and spread over the
# seeds, from the experiment's own table (tables/rms.csv as records).
#
# Cells are marked `# %%` (VS Code, Jupytext, Spyder run them one by one); as
# a script:
#
#     PYTHONPATH=build/lib/python3/dist-packages /usr/bin/python3 \
#         examples/python/paper_experiment.py --output results/paper_py
#
# (docs/python.md). An interrupted run resumes: finished runs are kept.

# %%
import argparse
import os
import sys
import time

import matplotlib

matplotlib.use("Agg")  # files, no display
import matplotlib.pyplot as plt

import kestrel

HERE = os.path.dirname(os.path.abspath(__file__))
EXPERIMENT = os.path.join(HERE, "..", "..", "configs", "paper", "experiment.yaml")

parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("--output", default="results/paper_py", help="the experiment's folder")
parser.add_argument("--seeds", type=int, default=2, help="seeds 1..N (the file has 3)")
parser.add_argument("--jobs", type=int, default=None, help="runs in parallel (default: the cores)")
# In a notebook there are no arguments to parse.
args = parser.parse_args(sys.argv[1:] if __name__ == "__main__" and "ipykernel" not in sys.modules else [])

# %% [markdown]
# ## Run the experiment
# Each seed simulates a fresh realisation of the scenario; every variant runs
# on every seed as its own `kestrel run` process.

# %%
start = time.monotonic()
experiment = kestrel.run_experiment(EXPERIMENT, output_dir=args.output, seeds=args.seeds, jobs=args.jobs,
                                    check=True)
print(f"{len(experiment.variants)} variants x {len(experiment.seeds)} seeds in "
      f"{time.monotonic() - start:.1f} s, outputs in {experiment.output_dir}")
print(experiment.rms_markdown)

# %% [markdown]
# ## The tables
# `experiment.tables["rms"].records` is a list of dicts, one per variant, with
# the columns of tables/rms.csv (`n`, then `<column>_mean` and `<column>_std`
# for N, E, D, 3D, roll, pitch, yaw). With pandas, `experiment.to_pandas("rms")`.

# %%
rms = experiment.tables["rms"].records
for row in rms:
    print(f"{row['variant']:22s} 3D RMS {row['3D_mean']:.3f} m  (std {row['3D_std']}, n = {row['n']})")
# The paired table: each variant against each baseline, seed by seed; here
# against the first baseline (IMU + LiDAR).
paired = [r for r in experiment.tables["paired_rms"].records if r["baseline"] == "imu_lidar"]
for row in paired:
    print(f"{row['variant']:22s} vs {row['baseline']:20s} 3D: {row['3D_diff_mean']:+.3f} m "
          f"[{row['3D_ci_low']:+.3f}, {row['3D_ci_high']:+.3f}]")

# %% [markdown]
# ## One figure: 3D position RMS per variant

# %%
names = [r["variant"] for r in rms]
means = [r["3D_mean"] for r in rms]
stds = [r["3D_std"] if isinstance(r["3D_std"], float) else 0.0 for r in rms]
fig, ax = plt.subplots(figsize=(8, 4))
ax.bar(range(len(names)), means, yerr=stds, capsize=4, color="tab:blue")
ax.set_xticks(range(len(names)))
ax.set_xticklabels(names, rotation=30, ha="right")
ax.set_ylabel("3D position RMS [m]")
ax.set_title(f"Paper experiment, {len(experiment.seeds)} seeds (mean, std over seeds)")
fig.tight_layout()
figure = os.path.join(experiment.output_dir, "rms_3d_per_variant.png")
fig.savefig(figure, dpi=120)
print(f"figure: {figure}")

# %%
assert len(rms) == 8 and all(r["n"] == args.seeds for r in rms), rms
assert os.path.getsize(figure) > 10000, figure
