"""kane.sweep on a 2-process LocalCluster: equality with the serial run, a killed
worker, error rows, resume.

The stand-in func (sweep_standin.VanDerPol) gives each case a result that does
not depend on its chunk, so the chunked run must equal the one-call serial
run bit for bit.
"""

import os
import signal
import sys
import threading
import time

import pytest

for _mod in ("numpy", "pandas", "pyarrow", "distributed", "tqdm"):
    pytest.importorskip(
        _mod,
        reason=f"kane.sweep tests need the [dask] extra ({_mod}): pip install './python[dask]'",
    )

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from distributed import Client, LocalCluster  # noqa: E402

from kane.sweep import SweepMismatchError, _normalize, sweep  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sweep_standin import N_CASES, VanDerPol, make_table, mixed_objects  # noqa: E402

CHUNK = 10
N_CHUNKS = N_CASES // CHUNK


def assert_equals_serial(res, table, func):
    """Every case once, in order, equal bit for bit to one serial call on the whole table."""
    serial = VanDerPol(steps=func.steps, dt=func.dt)  # not counted, not slowed
    ref = serial({k: v.copy() for k, v in table.items()})
    assert len(res) == len(table["seed"])
    assert np.array_equal(res["seed"].to_numpy(), table["seed"])
    for name in ("mu", "x0", "v0"):
        assert np.array_equal(res[name].to_numpy(), table[name])
    for name in ("x_end", "v_end", "energy_end"):
        assert np.array_equal(res[name].to_numpy(), ref[name], equal_nan=True), name
    expected_status = np.where(ref["error"] != "", "error", "ok")
    assert list(res["status"]) == list(expected_status)


def calls_per_chunk(counter_dir):
    counts = {}
    for f in os.listdir(counter_dir):
        chunk = int(f.split("-")[0]) // CHUNK
        counts[chunk] = counts.get(chunk, 0) + 1
    return counts


@pytest.fixture(scope="module")
def client():
    cluster = LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    )
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_200_cases_equal_serial(client, tmp_path):
    func = VanDerPol()
    table = make_table()
    t0 = time.perf_counter()
    res = sweep(func, table, client=client, chunk_size=CHUNK, out_dir=tmp_path, progress=False)
    print(f"200-case sweep on 2 workers: {time.perf_counter() - t0:.2f} s")
    assert_equals_serial(res, table, func)
    assert (res["status"] == "ok").all() and (res["error"] == "").all()
    assert sorted(p.name for p in tmp_path.glob("chunk-*.parquet")) == [
        f"chunk-{i:05d}.parquet" for i in range(N_CHUNKS)
    ]


def test_dataframe_index_kept(client):
    table = make_table(37)
    df = pd.DataFrame(table, index=pd.Index([f"case{i}" for i in range(37)], name="id"))
    df["label"] = [f"run {i % 3}" for i in range(37)]  # a string parameter is hashed and kept
    res = sweep(VanDerPol(steps=10), df, client=client, chunk_size=8, progress=False)
    assert res.index.equals(df.index)
    assert list(res["label"]) == list(df["label"])
    assert_equals_serial(res.reset_index(drop=True), table, VanDerPol(steps=10))


def test_worker_killed_mid_sweep(client, tmp_path):
    calls, out = tmp_path / "calls", tmp_path / "out"
    calls.mkdir()
    func = VanDerPol(steps=100, sleep=0.25, counter_dir=str(calls))
    table = make_table(seed=2)
    pids_before = set(client.run(os.getpid).values())
    killed = []

    def killer():
        # Once a chunk has been saved, kill the worker of a chunk that started
        # less than 0.1 s ago: it is inside its 0.25 s sleep, so the worker
        # dies with that task in flight (and its result cannot have left).
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline and not killed:
            if any(out.glob("chunk-*.parquet")):
                for f in os.listdir(calls):
                    seed, pid = (int(s) for s in f.split("-")[:2])
                    fresh = time.time() - os.stat(calls / f).st_mtime < 0.1
                    if pid in pids_before and fresh:
                        os.kill(pid, signal.SIGKILL)
                        killed.append((seed // CHUNK, pid))
                        break
            time.sleep(0.002)

    thread = threading.Thread(target=killer)
    thread.start()
    res = sweep(func, table, client=client, chunk_size=CHUNK, out_dir=out, progress=False)
    thread.join()
    assert killed, "the test did not manage to kill a worker during the sweep"
    chunk, pid = killed[0]
    assert pid not in set(client.run(os.getpid).values())
    counts = calls_per_chunk(calls)
    assert counts[chunk] >= 2, "the killed worker's chunk was not rerun"
    assert set(counts) == set(range(N_CHUNKS))
    assert_equals_serial(res, table, func)
    assert res.index.is_unique and (res["status"] == "ok").all()


def test_failing_case_is_an_error_row(client):
    table = make_table(50)
    table["mu"][[3, 17, 44]] = -1.0
    func = VanDerPol(steps=20)
    res = sweep(func, table, client=client, chunk_size=CHUNK, progress=False)
    assert_equals_serial(res, table, func)
    bad = res["status"] != "ok"
    assert list(res.index[bad]) == [3, 17, 44]
    assert (res.loc[bad, "error"] == "mu must be non-negative").all()
    assert res.loc[bad, "x_end"].isna().all() and res.loc[~bad, "x_end"].notna().all()


def test_chunk_exception_becomes_error_rows(client, tmp_path):
    calls, out = tmp_path / "calls", tmp_path / "out"
    calls.mkdir()
    table = make_table(50)
    func = VanDerPol(steps=20, counter_dir=str(calls), explode=23)
    res = sweep(
        func, table, client=client, chunk_size=CHUNK, out_dir=out, retries=1, progress=False
    )
    in_chunk = (res.index >= 20) & (res.index < 30)
    assert (res.loc[in_chunk, "status"] == "error").all()
    assert res.loc[in_chunk, "error"].str.contains("ValueError: chunk with seed 23 exploded").all()
    assert res.loc[in_chunk, "x_end"].isna().all()
    assert (res.loc[~in_chunk, "status"] == "ok").all()
    ok = VanDerPol(steps=20)({k: v[~in_chunk] for k, v in table.items()})
    assert np.array_equal(res.loc[~in_chunk, "x_end"].to_numpy(), ok["x_end"])
    assert calls_per_chunk(calls)[2] == 2  # the first run and one retry
    # The error rows are the chunk's saved result: a resume reruns nothing.
    again = sweep(func, table, client=client, chunk_size=CHUNK, out_dir=out, progress=False)
    assert len(os.listdir(calls)) == 4 + 2
    pd.testing.assert_frame_equal(again, res)


def test_resume_reruns_only_missing_chunks(client, tmp_path):
    calls, out = tmp_path / "calls", tmp_path / "out"
    calls.mkdir()
    func = VanDerPol(steps=50, counter_dir=str(calls))
    table = make_table(seed=3)
    first = sweep(func, table, client=client, chunk_size=CHUNK, out_dir=out, progress=False)
    assert calls_per_chunk(calls) == {i: 1 for i in range(N_CHUNKS)}
    missing = [0, 7, 19]
    for i in missing:
        (out / f"chunk-{i:05d}.parquet").unlink()
    (out / "chunk-00011.parquet").write_bytes(b"not parquet")  # a damaged file is rerun too
    resumed = sweep(func, table, client=client, chunk_size=CHUNK, out_dir=out, progress=False)
    rerun = {i: 2 for i in missing + [11]}
    assert calls_per_chunk(calls) == {i: rerun.get(i, 1) for i in range(N_CHUNKS)}
    pd.testing.assert_frame_equal(resumed, first)
    assert_equals_serial(resumed, table, func)
    # A finished sweep resumes without any cluster (client=None starts none).
    done = sweep(func, table, chunk_size=CHUNK, out_dir=out, progress=False)
    pd.testing.assert_frame_equal(done, first)
    assert len(os.listdir(calls)) == N_CHUNKS + 4, calls_per_chunk(calls)


def test_resume_with_another_table_refused(client, tmp_path):
    func = VanDerPol(steps=5)
    table = make_table(40)
    sweep(func, table, client=client, chunk_size=CHUNK, out_dir=tmp_path, progress=False)
    other = {k: v.copy() for k, v in table.items()}
    other["mu"][5] += 1e-12
    with pytest.raises(SweepMismatchError, match="table_sha256"):
        sweep(func, other, client=client, chunk_size=CHUNK, out_dir=tmp_path, progress=False)
    with pytest.raises(SweepMismatchError, match="chunk_size"):
        sweep(func, table, client=client, chunk_size=8, out_dir=tmp_path, progress=False)
    with pytest.raises(SweepMismatchError, match="meta"):
        sweep(
            func,
            table,
            client=client,
            chunk_size=CHUNK,
            out_dir=tmp_path,
            meta={"v": 2},
            progress=False,
        )
    fresh = sweep(
        func, other, client=client, chunk_size=CHUNK, out_dir=tmp_path, resume=False, progress=False
    )
    assert_equals_serial(fresh, other, func)


def test_table_validation():
    with pytest.raises(ValueError, match="differ in length"):
        sweep(VanDerPol(), {"a": np.zeros(3), "b": np.zeros(4)})
    with pytest.raises(ValueError, match="reserved"):
        sweep(VanDerPol(), {"status": np.zeros(3)})
    with pytest.raises(ValueError, match="chunk_size"):
        sweep(VanDerPol(), make_table(4), chunk_size=0)
    with pytest.raises(TypeError, match="DataFrame or a dict"):
        sweep(VanDerPol(), [1, 2, 3])


def test_normalize_rules():
    params = {"a": np.array([1.0, 2.0]), "b": np.array([3, 4])}
    out = _normalize(
        {
            "a": np.array([1.0, 2.0]),
            "b": np.array([3, 5]),
            "y": np.ones((2, 3)),
            "error": ["", "bad"],
        },
        params,
        2,
        np,
    )
    assert list(out) == ["y_0", "y_1", "y_2", "b_out", "status", "error"]
    assert list(out["status"]) == ["ok", "error"]
    with pytest.raises(ValueError, match="expected \\(2,\\)"):
        _normalize({"y": np.ones(3)}, params, 2, np)
    with pytest.raises(TypeError, match="mapping"):
        _normalize([1, 2], params, 2, np)


def test_progress_prints_dashboard_and_counts_cases(client, capsys):
    sweep(VanDerPol(steps=5), make_table(30), client=client, chunk_size=CHUNK, progress=True)
    err = capsys.readouterr().err
    assert f"Dask dashboard at {client.dashboard_link}" in err
    assert "30/30" in err  # the tqdm bar, in cases


def test_results_arrow_cannot_hold_are_error_rows(client):
    table = make_table(30)
    res = sweep(mixed_objects, table, client=client, chunk_size=CHUNK, progress=False)
    bad = (res.index >= 10) & (res.index < 20)
    assert (res.loc[bad, "status"] == "error").all()
    assert res.loc[bad, "error"].str.contains("cannot be stored").all()
    assert np.array_equal(res.loc[~bad, "y"].to_numpy(), table["mu"][~bad] * 2.0)


def test_chunk_lost_to_the_cluster_is_not_saved(client, tmp_path):
    # Last in the module: the worker it kills restarts while the cluster closes.
    # A chunk that kills every worker it runs on ends as KilledWorker after
    # the scheduler's allowed failures (set to 0 here to keep the test short):
    # error rows, not saved, so that a resume reruns it.
    calls, out = tmp_path / "calls", tmp_path / "out"
    calls.mkdir()
    table = make_table(60)
    scheduler = client.cluster.scheduler
    allowed = scheduler.allowed_failures
    scheduler.allowed_failures = 0
    try:
        res = sweep(
            VanDerPol(steps=20, counter_dir=str(calls), suicide=33),
            table,
            client=client,
            chunk_size=CHUNK,
            out_dir=out,
            progress=False,
        )
    finally:
        scheduler.allowed_failures = allowed
    chunk = res.index // CHUNK
    lost = set(chunk[res["status"] != "ok"])
    # The suicidal chunk, and any other that the dying worker held.
    assert 3 in lost and len(lost) <= 3
    bad = chunk.isin(lost)
    assert res.loc[bad, "error"].str.contains("KilledWorker").all()
    assert res.loc[bad, "error"].str.contains("not saved").all()
    saved = {int(p.stem.split("-")[1]) for p in out.glob("chunk-*.parquet")}
    assert saved == set(range(6)) - lost
    # Resumed with a func that survives: only the lost chunks run.
    before = calls_per_chunk(calls)
    resumed = sweep(
        VanDerPol(steps=20, counter_dir=str(calls)),
        table,
        client=client,
        chunk_size=CHUNK,
        out_dir=out,
        progress=False,
    )
    after = calls_per_chunk(calls)
    assert {i for i in after if after[i] != before.get(i, 0)} == lost
    assert_equals_serial(resumed, table, VanDerPol(steps=20))
    assert (resumed["status"] == "ok").all()
