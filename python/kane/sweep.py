"""Parameter sweeps on Dask: many cases, chunked into tasks, fault tolerant, resumable.

A sweep takes a parameter table (one row per case) and a function that maps a
*chunk* of cases to result columns, runs the chunks as Dask tasks on a
``dask.distributed`` cluster, and returns one results table: the parameters,
the result columns, and ``status`` / ``error`` per case, in the input order.

>>> def energy(chunk):                      # doctest: +SKIP
...     return {"kinetic_energy": 0.5 * chunk["mass"] * chunk["speed"] ** 2}
>>> results = sweep(energy, {"mass": m, "speed": v}, out_dir="study")  # doctest: +SKIP

The rules:

* **The func** receives ``dict[str, numpy.ndarray]``: the chunk's parameter
  columns (1-D, of one length ``n``, the table's dtypes; copies) and returns
  a mapping of result columns of length ``n`` (a 2-D ``(n, k)`` array becomes
  the columns ``name_0 .. name_{k-1}``). A dict of arrays, not a DataFrame:
  it is what a compiled batch entry point (``run_space_robot_cases``) takes,
  and the workers need no pandas. The func decides per case: it may return
  ``status`` (``"ok"`` for a good case) and ``error`` (``""`` for none);
  without ``status`` a case is ``"error"`` where ``error`` is non-empty. A
  result column named like a parameter is dropped if equal to it (a func
  that echoes its inputs), else kept as ``name_out``. ``case`` is reserved.
* **Chunks**: cases ``[i*chunk_size, (i+1)*chunk_size)`` are chunk ``i``,
  one Dask task; it should run much longer than a task's overhead.
* **A chunk that raises** (a bug in the func, a malformed return) is retried
  ``retries`` times by Dask, then becomes error rows for its cases
  (``status == "error"``, ``error`` the exception), saved like any result: a
  resume does not rerun it; so does a chunk whose results Arrow cannot hold.
  A chunk lost to the *cluster* (its workers died
  ``distributed.scheduler.allowed-failures`` times, the connection closed)
  also becomes error rows but is not saved, so a resume reruns it.
* **A worker killed mid-sweep** loses nothing: the scheduler reruns its tasks
  on other workers; the client accepts one result per chunk id and checks at
  the end that every case appears exactly once.
* **Files** (``out_dir`` given): ``manifest.json`` (the table's SHA-256, the
  number of cases, ``chunk_size`` and ``meta``) and one
  ``chunk-00042.parquet`` per chunk (``case`` and the results), written by
  the client as each chunk arrives, to a temporary name then renamed, so a
  file that exists is complete. ``resume=True`` reruns only the chunks
  without a readable file and refuses (:class:`SweepMismatchError`) a
  directory whose manifest names another table, chunk size or ``meta``;
  ``resume=False`` deletes the manifest and chunk files there and starts anew.
* **The cluster**: ``client=None`` starts a ``LocalCluster`` (``n_workers``
  processes, one thread each) for the sweep; a ``dask.distributed.Client``
  runs it wherever it points (dask-jobqueue, dask-kubernetes, ...). Workers
  must be able to import ``kane`` and the func's module.
* **The func is shipped once per worker**, as a worker plugin: the scheduler
  keeps it and hands it to every worker that joins (one the nanny restarts
  after a crash, one a job queue adds later), so a task carries only its
  chunk. (``client.scatter(func, broadcast=True)`` would ship it once too,
  but scattered data lives only on the workers present at scatter time: lose
  them all and the tasks fail for a lost dependency.)
* **Progress**: with ``progress=True`` the dashboard link goes to stderr and
  a tqdm bar counts cases as chunks complete.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import traceback
import uuid
from pathlib import Path

__all__ = ["SpaceRobotCases", "SweepMismatchError", "space_robot_sweep", "sweep"]

MANIFEST = "manifest.json"
FORMAT = "kane.sweep/1"
RESERVED = ("case", "status", "error")


class SweepMismatchError(ValueError):
    """A resumed sweep's directory belongs to another table, chunk size or meta."""


def _require():
    """Import the optional dependencies, or say which extra provides them."""
    try:
        import distributed  # noqa: F401
        import numpy as np
        import pandas as pd
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            f"kane.sweep needs the 'dask' extra ({e.name} is missing): "
            "pip install 'kane[dask]' (or pip install './python[dask]')"
        ) from e
    return np, pd, pa, pq


# ---------------------------------------------------------------- the table


def _columns(table, np, pd):
    """``(columns, index)``: the table as a dict of 1-D arrays and its index."""
    if isinstance(table, pd.DataFrame):
        names = list(table.columns)
        if len(set(names)) != len(names):
            raise ValueError("the parameter table has duplicate column names")
        columns = {}
        for name in names:
            if not isinstance(name, str):
                raise TypeError(f"parameter column names must be str, got {name!r}")
            columns[name] = table[name].to_numpy()
        index = table.index
    elif hasattr(table, "items"):
        columns = {}
        for name, values in table.items():
            if not isinstance(name, str):
                raise TypeError(f"parameter column names must be str, got {name!r}")
            a = np.asarray(values)
            if a.ndim != 1:
                raise ValueError(f"parameter column {name!r} has shape {a.shape}, expected 1-D")
            columns[name] = a
        lengths = {len(a) for a in columns.values()}
        if len(lengths) > 1:
            got = {k: len(a) for k, a in columns.items()}
            raise ValueError(f"parameter columns differ in length: {got}")
        index = pd.RangeIndex(lengths.pop() if lengths else 0)
    else:
        raise TypeError(
            f"table must be a pandas DataFrame or a dict of arrays, got {type(table).__name__}"
        )
    if not columns:
        raise ValueError("the parameter table has no columns")
    for name in RESERVED:
        if name in columns:
            raise ValueError(f"parameter column name {name!r} is reserved by kane.sweep")
    return columns, index


def _table_hash(columns, np, pd):
    """SHA-256 of the column names, dtypes and values (not the index)."""
    h = hashlib.sha256(FORMAT.encode())
    for name, a in columns.items():
        h.update(b"\0" + name.encode() + b"\0" + a.dtype.str.encode() + b"\0")
        h.update(str(len(a)).encode())
        if a.dtype.kind in "biufcmM":
            h.update(np.ascontiguousarray(a).tobytes())
        else:  # strings, objects: pandas' stable (fixed-key) hash of each value
            h.update(pd.util.hash_array(a.astype(object)).tobytes())
    return h.hexdigest()


# ---------------------------------------------------------- the worker side


def _normalize(out, params, n, np):
    """The func's return as validated 1-D columns, ``status`` and ``error`` last."""
    if not hasattr(out, "items"):
        raise TypeError(f"func must return a mapping of result columns, got {type(out).__name__}")
    cols = {}
    for name, values in out.items():
        name = str(name)
        a = np.asarray(values)
        if a.ndim == 2 and a.shape[0] == n and name not in ("status", "error"):
            for j in range(a.shape[1]):
                cols[f"{name}_{j}"] = a[:, j]
            continue
        if a.ndim != 1 or a.shape[0] != n:
            raise ValueError(f"result column {name!r} has shape {a.shape}, expected ({n},)")
        cols[name] = a
    if "case" in cols:
        raise ValueError("result column name 'case' is reserved by kane.sweep")
    error = cols.pop("error", None)
    status = cols.pop("status", None)
    error = ["" if _missing(e) else str(e) for e in (error if error is not None else [""] * n)]
    if status is None:
        status = ["error" if e else "ok" for e in error]
    else:
        status = ["error" if _missing(s) else str(s) for s in status]
    for name in [k for k in cols if k in params]:
        a = cols.pop(name)
        p = params[name]
        same = a.dtype == p.dtype and (
            np.array_equal(a, p, equal_nan=True) if a.dtype.kind in "fc" else np.array_equal(a, p)
        )
        if not same:
            cols[f"{name}_out"] = a
    cols["status"] = np.array(status, dtype=object)
    cols["error"] = np.array(error, dtype=object)
    return cols


def _missing(x):
    return x is None or (isinstance(x, float) and x != x)


def _run_chunk(plugin_name, columns, lo, hi):
    """The Dask task: look the func up in this worker's plugin and run cases ``lo..hi``.

    Returns a dict of numpy arrays (``case``, results, ``status``, ``error``):
    the workers need numpy and the func, not pandas or pyarrow.
    """
    import numpy as np
    from distributed import get_worker

    func = get_worker().plugins[plugin_name].func
    out = func({k: v.copy() for k, v in columns.items()})
    cols = _normalize(out, columns, hi - lo, np)
    return {"case": np.arange(lo, hi, dtype=np.int64), **cols}


def _check_worker(plugin_name):
    """One task before the sweep: can a worker import kane and see the plugin's func?

    A task, not ``client.run`` on every worker: a broadcast that meets a
    worker that has just died waits for its connection timeout.
    """
    from distributed import get_worker

    return type(get_worker().plugins[plugin_name].func).__name__


_PLUGIN_CLASS = None


def _plugin_class():
    # Built on first use so that importing kane.sweep imports no Dask; named
    # and cached at module level (see __getattr__) so that it pickles by
    # reference and unpickles on the workers.
    global _PLUGIN_CLASS
    if _PLUGIN_CLASS is None:
        from distributed.diagnostics.plugin import WorkerPlugin

        class _FuncPlugin(WorkerPlugin):
            """Holds a sweep's func on each worker (the scheduler re-sends it to new workers)."""

            idempotent = True

            def __init__(self, func):
                self.func = func

        _FuncPlugin.__module__ = __name__
        _FuncPlugin.__qualname__ = "_FuncPlugin"
        _PLUGIN_CLASS = _FuncPlugin
    return _PLUGIN_CLASS


def __getattr__(name):
    if name == "_FuncPlugin":
        return _plugin_class()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


# ---------------------------------------------------------- the client side


def _chunk_path(out_dir, i):
    return out_dir / f"chunk-{i:05d}.parquet"


def _write_atomic(path, write):
    tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex}.tmp")
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def _prepare_dir(out_dir, manifest, resume):
    """Create or check ``out_dir``; return the chunk ids whose files are already there."""
    out_dir.mkdir(parents=True, exist_ok=True)
    for stray in out_dir.glob(".chunk-*.tmp"):
        stray.unlink()
    mpath = out_dir / MANIFEST
    chunk_files = sorted(out_dir.glob("chunk-*.parquet"))
    if mpath.exists() and resume:
        old = json.loads(mpath.read_text())
        for key in ("format", "table_sha256", "n_cases", "chunk_size", "meta"):
            if old.get(key) != manifest[key]:
                raise SweepMismatchError(
                    f"{out_dir} holds a sweep with another {key} "
                    f"({old.get(key)!r}, this sweep: {manifest[key]!r}); "
                    "resume it with the same table, chunk_size and meta, "
                    "or pass resume=False to start it anew, or choose another out_dir"
                )
    else:
        if chunk_files and not mpath.exists() and resume:
            raise SweepMismatchError(
                f"{out_dir} holds chunk files but no {MANIFEST}: cannot tell which sweep "
                "they belong to; pass resume=False to delete them, or choose another out_dir"
            )
        for f in chunk_files:
            f.unlink()
        chunk_files = []
        _write_atomic(mpath, lambda p: p.write_text(json.dumps(manifest, indent=2) + "\n"))
    return {int(f.stem.split("-")[1]): f for f in chunk_files}


def _read_chunk(path, lo, hi, pq, np):
    """A saved chunk, or None (with a warning) if it is unreadable or not that chunk's cases."""
    try:
        t = pq.read_table(path)
        case = t.column("case").to_numpy()
        if not {"status", "error"} <= set(t.column_names):
            why = "it has no status or error column"
        elif np.array_equal(case, np.arange(lo, hi)):
            return t
        else:
            why = "its cases are not the chunk's"
    except Exception as e:  # a damaged file is rerun, never trusted
        why = f"{type(e).__name__}: {e}"
    print(f"kane.sweep: rerunning {path.name} ({why})", file=sys.stderr)
    return None


def _describe(func):
    named = func if hasattr(func, "__qualname__") else type(func)
    return f"{getattr(named, '__module__', '?')}.{named.__qualname__}"


def _lost_to_cluster(exc):
    """Whether a failed future was lost to the cluster rather than raised by the func."""
    from asyncio import CancelledError

    from distributed.comm.core import CommClosedError
    from distributed.scheduler import KilledWorker

    return isinstance(exc, (KilledWorker, CancelledError, CommClosedError))


def sweep(
    func,
    table,
    *,
    client=None,
    n_workers=None,
    chunk_size=100,
    out_dir=None,
    resume=True,
    progress=True,
    retries=1,
    meta=None,
):
    """Run ``func`` over every case of ``table`` on a Dask cluster; one results row per case.

    Parameters
    ----------
    func : callable
        ``func(chunk: dict[str, numpy.ndarray]) -> Mapping[str, array-like]``,
        picklable (a module-level function or an instance of a module-level
        class); see the module documentation for the rules on its return.
    table : pandas.DataFrame or dict of 1-D arrays
        One row per case; column names are ``str`` and not ``case``,
        ``status`` or ``error``.
    client : dask.distributed.Client, optional
        Where to run. ``None``: a ``LocalCluster`` of ``n_workers`` processes,
        one thread each, started only if some chunk has to run and closed
        afterwards.
    n_workers : int, optional
        The size of that ``LocalCluster`` (default ``os.cpu_count()``); not
        with ``client``.
    chunk_size : int
        Cases per task (default 100). Part of the manifest: a resume must use
        the same value.
    out_dir : str or os.PathLike, optional
        Where the manifest and one Parquet file per chunk are written as the
        chunks complete. ``None``: nothing is written and nothing resumes.
    resume : bool
        With ``out_dir``: rerun only the chunks without a file (``True``), or
        delete the sweep's files there and start anew (``False``).
    progress : bool
        Print the dashboard link and show a tqdm bar (on stderr).
    retries : int
        How often Dask reruns a chunk whose func raised before its cases
        become error rows (default 1).
    meta : JSON-serializable, optional
        What else defines the results (the func's options, a version): kept in
        the manifest; a resume with another ``meta`` is refused.

    Returns
    -------
    pandas.DataFrame
        The table's index; its parameter columns, then the result columns
        (columns a failed chunk lacks are null there, so an integer column
        with error rows is float), then ``status`` and ``error``.

    Raises
    ------
    SweepMismatchError
        ``out_dir`` holds another sweep (see ``resume``).
    ValueError, TypeError
        A malformed table, or a non-positive ``chunk_size``.
    RuntimeError
        The workers cannot run the func (e.g. cannot import ``kane``).
    """
    np, pd, pa, pq = _require()
    if not isinstance(chunk_size, int) or isinstance(chunk_size, bool) or chunk_size < 1:
        raise ValueError(f"chunk_size must be a positive int, got {chunk_size!r}")
    if not isinstance(retries, int) or retries < 0:
        raise ValueError(f"retries must be a non-negative int, got {retries!r}")
    if client is not None and n_workers is not None:
        raise ValueError("n_workers sizes the LocalCluster started without a client: not both")
    columns, index = _columns(table, np, pd)
    n = len(index)
    n_chunks = -(-n // chunk_size)
    bounds = [(i * chunk_size, min(n, (i + 1) * chunk_size)) for i in range(n_chunks)]
    manifest = {
        "format": FORMAT,
        "table_sha256": _table_hash(columns, np, pd),
        "n_cases": n,
        "chunk_size": chunk_size,
        "n_chunks": n_chunks,
        "columns": list(columns),
        "meta": json.loads(json.dumps(meta)),
        "func": _describe(func),  # informative: a func cannot be compared
    }
    done = {}  # chunk id -> pyarrow.Table
    if out_dir is not None:
        out_dir = Path(out_dir)
        for i, path in _prepare_dir(out_dir, manifest, resume).items():
            if i < n_chunks:
                t = _read_chunk(path, *bounds[i], pq, np)
                if t is not None:
                    done[i] = t
    todo = [i for i in range(n_chunks) if i not in done]
    if todo:
        own = client is None
        if own:
            from distributed import Client, LocalCluster

            cluster = LocalCluster(
                n_workers=n_workers or os.cpu_count() or 1, threads_per_worker=1, processes=True
            )
            client = Client(cluster)
        try:
            _run(
                client, func, columns, bounds, todo, done, out_dir, progress, retries, n, np, pa, pq
            )
        finally:
            if own:
                client.close()
                cluster.close()
    return _assemble(columns, index, bounds, done, np, pd, pa)


def _run(client, func, columns, bounds, todo, done, out_dir, progress, retries, n, np, pa, pq):
    from distributed import as_completed
    from tqdm.auto import tqdm

    token = uuid.uuid4().hex[:12]
    name = f"kane-sweep-{token}"
    client.register_plugin(_plugin_class()(func), name=name)
    try:
        try:
            client.submit(_check_worker, name, pure=False).result()
        except Exception as e:
            raise RuntimeError(
                f"the workers cannot run the sweep's func ({type(e).__name__}: {e}); "
                "install kane and the func's module on every worker"
            ) from e
        if progress:
            print(f"kane.sweep: Dask dashboard at {client.dashboard_link}", file=sys.stderr)
        # One map (one message) for all chunks; results are fetched in the
        # client's event loop as they complete (as_completed with_results),
        # not by one blocking round trip per chunk.
        keys = [f"{name}-chunk-{i:05d}" for i in todo]
        chunk_of = dict(zip(keys, todo))
        futures = client.map(
            _run_chunk,
            [name] * len(todo),
            [{k: v[slice(*bounds[i])].copy() for k, v in columns.items()} for i in todo],
            [bounds[i][0] for i in todo],
            [bounds[i][1] for i in todo],
            key=keys,
            retries=retries,
        )
        cases_done = sum(bounds[i][1] - bounds[i][0] for i in done)
        bar = tqdm(
            total=n,
            initial=cases_done,
            unit="case",
            desc="kane sweep",
            disable=not progress,
            file=sys.stderr,
        )
        with bar:
            for f, result in as_completed(futures, with_results=True, raise_errors=False):
                i = chunk_of[f.key]
                lo, hi = bounds[i]
                status = f.status
                f.release()
                if i in done:  # a chunk id is accepted once, whatever Dask reports
                    continue
                save = out_dir is not None
                msg = None
                if status == "finished":
                    try:
                        t = pa.table(result)
                    except (pa.ArrowException, TypeError, ValueError) as e:
                        msg = f"the func's results cannot be stored ({type(e).__name__}: {e})"
                else:
                    exc = result[1] if isinstance(result, tuple) else result
                    lost = _lost_to_cluster(exc)
                    save = save and not lost
                    msg = "".join(traceback.format_exception_only(type(exc), exc)).strip()
                    if lost:
                        msg += " (lost to the cluster, not saved: a resume reruns this chunk)"
                if msg is not None:
                    t = pa.table(
                        {
                            "case": np.arange(lo, hi, dtype=np.int64),
                            "status": ["error"] * (hi - lo),
                            "error": [msg] * (hi - lo),
                        }
                    )
                if save:
                    _write_atomic(_chunk_path(out_dir, i), lambda p, t=t: pq.write_table(t, p))
                done[i] = t
                bar.update(hi - lo)
    finally:
        try:
            client.unregister_worker_plugin(name)
        except Exception:  # a cluster gone away keeps no plugin to remove
            pass


def _assemble(columns, index, bounds, done, np, pd, pa):
    """One frame: parameters, results and status, checked to hold each case exactly once."""
    n = len(index)
    params = pd.DataFrame(columns, index=pd.RangeIndex(n))
    if not done:
        out = params.assign(status=pd.Series([], dtype=object), error=pd.Series([], dtype=object))
        out.index = index
        return out
    tables = [done[i] for i in range(len(bounds))]
    results = pa.concat_tables(tables, promote_options="permissive").to_pandas()
    case = results.pop("case").to_numpy()
    if not np.array_equal(case, np.arange(n)):
        raise RuntimeError(
            "internal error: the sweep's results do not hold every case exactly once"
        )
    tail = results[["status", "error"]]
    body = results.drop(columns=["status", "error"])
    out = pd.concat([params, body, tail], axis=1)
    out.index = index
    return out


# ------------------------------------------------------- the space robot


class SpaceRobotCases:
    """The func of :func:`space_robot_sweep`: a chunk through ``run_space_robot_cases``.

    A small picklable description (the options), not a model: each case builds
    its own model from its parameters inside the compiled call, which releases
    the GIL and is deterministic, so a chunk's results do not depend on where
    or with how many others it runs.
    """

    def __init__(self, *, t_end, rtol, atol, method, threads=1):
        self.options = {
            "t_end": float(t_end),
            "rtol": float(rtol),
            "atol": float(atol),
            "method": str(method),
            "threads": int(threads),
        }

    def __call__(self, chunk):
        from kane.models import run_space_robot_cases

        return run_space_robot_cases(chunk, **self.options)


def space_robot_sweep(
    table, *, t_end=300.0, rtol=1e-8, atol=1e-10, method="rk45", threads=1, **options
):
    """Sweep the space robot over ``table`` (see :func:`sweep` for ``options``).

    ``table`` holds the columns ``kane.models.run_space_robot_cases`` takes
    (the robot's parameters and initial state per case). Its options
    ``t_end`` (s), ``rtol``, ``atol``, ``method`` and ``threads`` (threads
    per task: keep 1 when every worker has one thread) go to every chunk;
    all but ``threads`` (the results do not depend on it) also go into the
    manifest, so a resume with other options is refused. The result has one
    row per case: the parameters, the final state, the conservation drifts,
    the maximum drive torques, the wall time, ``status`` (``"ok"`` for a
    good case) and ``error``, as that call returns them.
    """
    # Fail here, not as a saved error row per chunk, if the compiled entry
    # point is missing (a build of kane without it).
    from kane.models import run_space_robot_cases  # noqa: F401

    func = SpaceRobotCases(t_end=t_end, rtol=rtol, atol=atol, method=method, threads=threads)
    # threads is left out: the compiled call is deterministic in it.
    meta = {"model": "space_robot", **{k: v for k, v in func.options.items() if k != "threads"}}
    if "meta" in options:
        meta["user"] = options.pop("meta")
    return sweep(func, table, meta=meta, **options)
