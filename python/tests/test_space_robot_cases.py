"""kane.models.run_space_robot_cases (the compiled step of kane.sweep's
space robot sweeps) and space_robot_sweep on a 2-process LocalCluster."""

import math

import numpy as np
import pytest

import kane
from kane.models import run_space_robot_cases

T_END = 5.0


def _table(n):
    rng = np.random.default_rng(7)
    return {
        "satellite_mass": 5.0 * (1.0 + 0.1 * rng.uniform(-1, 1, n)),
        "yellow_amplitude": math.radians(20.0) * (1.0 + 0.1 * rng.uniform(-1, 1, n)),
        "green_frequency": 0.8 * (1.0 + 0.1 * rng.uniform(-1, 1, n)),
        "initial_wx": 0.45 + 0.01 * rng.uniform(-1, 1, n),
    }


def test_seed_case_equals_the_space_robot_simulation():
    # One seed case (no columns given: the seed's values) against the
    # trajectory kane.models.space_robot() integrates, whose rows match the
    # Rust example's trajectory.csv (test_space_robot.py).
    r = run_space_robot_cases({"initial_wz": np.array([-0.02])}, t_end=T_END)
    assert r["status"] == ["ok"] and r["error"] == [""]
    traj = kane.models.space_robot().simulate(t_end=T_END)
    last = {name: traj[name][-1] for name in ("t", "x", "y", "z", "qw", "wx", "theta_y")}
    assert r["t_final"][0] == last["t"] == T_END
    for ours, theirs in [("x", "x"), ("y", "y"), ("z", "z"), ("qw", "qw"), ("wx", "wx"),
                         ("theta_y", "theta_y")]:
        assert r[ours][0] == pytest.approx(last[theirs], rel=1e-12, abs=1e-12), ours
    assert 0.0 < r["attitude_change"][0] < math.pi
    assert r["angular_momentum_drift"][0] < 1e-6


def test_threads_do_not_change_a_bit():
    table = _table(12)
    one = run_space_robot_cases(table, t_end=T_END, threads=1)
    two = run_space_robot_cases(table, t_end=T_END, threads=2)
    for name, col in one.items():
        if name == "wall_time":
            continue
        if isinstance(col, list):
            assert col == two[name], name
        else:
            assert np.array_equal(col.view(np.uint64), two[name].view(np.uint64)), name


def test_a_bad_case_is_an_error_row():
    table = {"length": np.array([1.0, -1.0, 1.1])}
    r = run_space_robot_cases(table, t_end=1.0)
    assert r["status"] == ["ok", "failed", "ok"]
    assert "length" in r["error"][1] and r["error"][0] == ""
    assert math.isnan(r["x"][1]) and not math.isnan(r["x"][2])


@pytest.mark.parametrize(
    "columns, message",
    [
        ({"mass": [1.0]}, "unknown column"),
        ({"length": [1.0, 2.0], "satellite_mass": [5.0]}, "entries"),
        ({"initial_roll": [0.1]}, "initial_pitch"),
        ({"length": [[1.0]]}, "length"),
        ({"length": ["x"]}, "length"),
    ],
)
def test_bad_tables_raise_value_error(columns, message):
    with pytest.raises(ValueError, match=message):
        run_space_robot_cases(columns, t_end=1.0)


def test_bad_options_raise_value_error():
    with pytest.raises(ValueError, match="method"):
        run_space_robot_cases({"length": [1.0]}, method="euler")
    with pytest.raises(ValueError, match="threads"):
        run_space_robot_cases({"length": [1.0]}, threads=0)


def test_sweep_on_a_local_cluster_equals_the_serial_run(tmp_path):
    pytest.importorskip("distributed", reason="the [dask] extra is not installed")
    from kane.sweep import space_robot_sweep

    table = _table(16)
    serial = run_space_robot_cases(table, t_end=T_END)
    result = space_robot_sweep(
        table, t_end=T_END, chunk_size=4, n_workers=2, out_dir=str(tmp_path), progress=False
    )
    assert list(result["status"]) == ["ok"] * 16
    for name in ("x", "qw", "attitude_change", "max_yellow_drive_torque"):
        assert np.array_equal(result[name].to_numpy(), serial[name]), name
