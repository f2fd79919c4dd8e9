"""`kane.models.space_robot().simulate()` reproduces the Rust example's
`space_robot_out/trajectory.csv` (cargo run --release --example space_robot)
to 1e-12 at every row; the example is run into a temporary directory."""

import os
import shutil
import subprocess

import numpy as np
import pytest

import kane
from conftest import REPO


@pytest.fixture(scope="module")
def rust_csv(tmp_path_factory):
    if shutil.which("cargo") is None:
        pytest.skip("cargo not found: the Rust example cannot be run for the reference")
    out = tmp_path_factory.mktemp("space_robot_out")
    subprocess.run(
        # --generic: the package's simulate runs the generic core, so the
        # same arithmetic; the example's default (the generated equations,
        # the same equations in another order) agrees to round-off grown
        # over 300 s (2e-11), which this bound is not about.
        ["cargo", "run", "--release", "-q", "--example", "space_robot", "--",
         "--out", str(out), "--no-plots", "--generic"],
        cwd=REPO,
        check=True,
    )
    path = out / "trajectory.csv"
    with open(path) as f:
        header = f.readline().strip().split(",")
    return header, np.loadtxt(path, delimiter=",", skiprows=1)


def test_trajectory_matches_rust_example(rust_csv):
    header, ref = rust_csv
    traj = kane.models.space_robot().simulate()
    assert traj.columns == header
    assert traj.data.shape == ref.shape
    # Relative to each column's scale (positions are ~5e6 m, angles ~1 rad).
    scale = np.maximum(1.0, np.max(np.abs(ref), axis=0))
    err = np.abs(traj.data - ref) / scale
    worst = np.unravel_index(np.argmax(err), err.shape)
    assert err.max() <= 1e-12, f"row {worst[0]} column {header[worst[1]]}: {err.max():.3e}"
    assert traj.stats["accepted_steps"] > 0


def test_trajectory_columns_and_conservation():
    traj = kane.models.space_robot().simulate(t_end=20.0)
    assert traj["t"][-1] == 20.0
    assert traj.angular_momentum_drift < 1e-6
    assert traj.linear_momentum_drift < 1e-6
    with pytest.raises(ValueError):
        traj["nope"]


def test_generic_simulate_agrees_with_space_robot():
    """kane.simulate on the space robot's model with the example's settings
    gives the same states as SpaceRobot.simulate at the output times."""
    r = kane.models.space_robot()
    traj = r.simulate(t_end=10.0, output_dt=0.5)
    t = traj["t"]
    sol = kane.simulate(r.model, r.initial_state(), (0.0, 10.0), t_eval=t)
    np.testing.assert_array_equal(sol.t, t)
    cols = ["x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz"]
    ref = np.column_stack([traj[c] for c in cols])
    # The samples of SpaceRobot.simulate normalize the dense output's
    # quaternion (off unit by ~1e-10 between steps); kane.simulate returns
    # the interpolant as it is.
    y = sol.y.copy()
    y[:, 3:7] /= np.linalg.norm(y[:, 3:7], axis=1)[:, None]
    assert np.max(np.abs(y[:, 3:7] - ref[:, 3:7])) <= 1e-15
    y = sol.y.copy()
    y[:, 3:7] = ref[:, 3:7]
    sol_y = y
    assert np.max(np.abs(sol_y - ref) / np.maximum(1.0, np.abs(ref))) <= 1e-12
