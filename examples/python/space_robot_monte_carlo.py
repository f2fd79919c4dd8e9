"""Monte Carlo dispersions of the space robot on a Dask LocalCluster.

    python examples/python/space_robot_monte_carlo.py --samples 2000 --workers 2 [--out DIR]

Draws ``--samples`` cases around the seed scenario (SPACE_ROBOT.md), runs them
with ``kane.sweep.space_robot_sweep`` on a ``LocalCluster`` of ``--workers``
processes (one thread each), and writes into DIR (default ``monte_carlo_out``):

* ``results.parquet``: one row per case: the dispersed parameters, the final
  state, the attitude change, the conservation drifts, the largest drive
  torques, the wall time, ``status`` and ``error``;
* ``summary.json``: ``samples``, ``workers``, ``wall_s`` (the sweep, without
  the cluster's start and a warm-up), ``cases_per_s``,
  ``failed``, and the attitude change's statistics;
* ``attitude_change.png``: the attitude change (the angle of the rotation
  from the initial to the final attitude) against each dispersed parameter.

The chunk files go to DIR/chunks as the sweep runs: interrupt it and run the
same command again, and it reruns only the missing chunks.

What is dispersed, uniformly (the seed's value and the half-width): the arm
masses (M/4 = 1.25 kg, 10 %) and the satellite mass (5 kg, 5 %) -- with
prescribed joint motion and no external force the motion depends on the
mass *ratios* only, so scaling every mass by one factor would change nothing
-- the arm lengths (1 m, 2 %), the arm amplitudes (20 deg and -10 deg, 10 %)
and rates (1.5 and 0.8 rad/s, 5 %), the initial attitude (body 1-2-3 angles
45, -84, 6 deg, 0.5 deg each) and body rates (0.45, 0.03, -0.02 rad/s,
0.01 rad/s each). Angles are in radians in the table, as the library takes them.
"""

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

DEG = math.pi / 180.0

# Column name -> (seed value, half-width of the uniform dispersion). The names
# are those ``kane.models.run_space_robot_cases`` takes (SpaceRobotParams'
# fields; the initial attitude as body 1-2-3 angles and the body rates).
DISPERSIONS = {
    "satellite_mass": (5.0, 0.05 * 5.0),
    "yellow_arm_mass": (1.25, 0.10 * 1.25),
    "green_arm_mass": (1.25, 0.10 * 1.25),
    "yellow_arm_length": (1.0, 0.02),
    "green_arm_length": (1.0, 0.02),
    "yellow_amplitude": (20.0 * DEG, 2.0 * DEG),
    "yellow_frequency": (1.5, 0.05 * 1.5),
    "green_amplitude": (-10.0 * DEG, 1.0 * DEG),
    "green_frequency": (0.8, 0.05 * 0.8),
    "initial_roll": (45.0 * DEG, 0.5 * DEG),
    "initial_pitch": (-84.0 * DEG, 0.5 * DEG),
    "initial_yaw": (6.0 * DEG, 0.5 * DEG),
    "initial_wx": (0.45, 0.01),
    "initial_wy": (0.03, 0.01),
    "initial_wz": (-0.02, 0.01),
}


# Shown in degrees in the plot.
ANGLES = {"yellow_amplitude", "green_amplitude", "initial_roll", "initial_pitch", "initial_yaw"}


def draw(samples, seed):
    """The parameter table: one row per case, drawn with a seeded generator."""
    rng = np.random.default_rng(seed)
    return {
        name: centre + half * rng.uniform(-1.0, 1.0, samples)
        for name, (centre, half) in DISPERSIONS.items()
    }


def plot(results, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = results[results["status"] == "ok"]
    change = np.degrees(ok["attitude_change"].to_numpy())
    names = list(DISPERSIONS)
    cols = 5
    rows = -(-len(names) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.7 * rows), sharey=True)
    for ax, name in zip(axes.flat, names):
        x = ok[name].to_numpy()
        unit = ""
        if name in ANGLES:
            x, unit = np.degrees(x), ", deg"
        ax.scatter(x, change, s=3, alpha=0.5)
        r = np.corrcoef(x, change)[0, 1] if len(x) > 1 else float("nan")
        ax.set_title(f"{name}{unit} (r = {r:+.2f})", fontsize=9)
        ax.tick_params(labelsize=7)
    for ax in axes.flat[len(names) :]:
        ax.set_visible(False)
    for ax in axes[:, 0]:
        ax.set_ylabel("attitude change, deg")
    fig.suptitle(f"Space robot: attitude change at t_end, {len(ok)} cases")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--samples", type=int, default=2000)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=Path("monte_carlo_out"))
    parser.add_argument("--t-end", type=float, default=300.0, help="s (default 300, the seed's)")
    parser.add_argument("--chunk-size", type=int, default=25, help="cases per Dask task")
    parser.add_argument("--seed", type=int, default=2026, help="of the random draws")
    parser.add_argument("--no-progress", action="store_true")
    args = parser.parse_args(argv)
    if args.samples < 1 or args.workers < 1:
        parser.error("--samples and --workers must be positive")

    from distributed import Client, LocalCluster

    from kane.sweep import space_robot_sweep

    args.out.mkdir(parents=True, exist_ok=True)
    table = draw(args.samples, args.seed)
    cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True)
    with cluster, Client(cluster) as client:
        # A warm-up sweep of a few short cases, not timed: it imports on every
        # worker and here what a chunk needs (seconds on a busy machine), so
        # that wall_s measures the sweep.
        warm = {k: v[: 2 * args.workers] for k, v in table.items()}
        space_robot_sweep(warm, t_end=1.0, client=client, chunk_size=1, progress=False)
        t0 = time.perf_counter()
        results = space_robot_sweep(
            table,
            t_end=args.t_end,
            rtol=1e-8,
            atol=1e-10,
            method="rk45",
            client=client,
            chunk_size=args.chunk_size,
            out_dir=args.out / "chunks",
            progress=not args.no_progress,
            meta={"seed": args.seed},
        )
        wall = time.perf_counter() - t0
    results.to_parquet(args.out / "results.parquet")
    failed = int((results["status"] != "ok").sum())
    ok = results.loc[results["status"] == "ok", "attitude_change"].to_numpy()
    summary = {
        "samples": args.samples,
        "workers": args.workers,
        "wall_s": wall,
        "cases_per_s": args.samples / wall,
        "failed": failed,
        "t_end": args.t_end,
        "chunk_size": args.chunk_size,
        "attitude_change_deg": {
            "mean": float(np.degrees(ok.mean())) if len(ok) else None,
            "std": float(np.degrees(ok.std())) if len(ok) else None,
            "min": float(np.degrees(ok.min())) if len(ok) else None,
            "max": float(np.degrees(ok.max())) if len(ok) else None,
        },
    }
    (args.out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    plot(results, args.out / "attitude_change.png")
    print(json.dumps(summary, indent=2))
    if failed:
        first = results.loc[results["status"] != "ok", "error"].iloc[0]
        print(f"{failed} cases failed; the first: {first}", file=sys.stderr)
    return 0


if __name__ == "__main__":  # the worker processes import this file without running it
    sys.exit(main())
