"""Throughput of space robot sweeps: the seed scenario (300 s, RK45, rtol
1e-8, atol 1e-10) N times, as the Rust batch (kane.models.run_space_robot_cases
in one process, 1 and 2 threads) and as a Dask sweep on a LocalCluster of 1
and 2 worker processes (one thread each), interleaved.

    python python/bench/space_robot_sweep_bench.py [--cases 2000] [--rounds 2]

Prints cases per second for each and the ratios the issue asks about (2
workers over 1; the Rust batch on 2 threads over the 2-worker sweep). Each
sweep starts its cluster before the clock starts and writes no files.
"""

import argparse
import os
import time

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=2000)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--chunk-size", type=int, default=50)
    args = ap.parse_args()

    from dask.distributed import Client, LocalCluster

    from kane.models import run_space_robot_cases
    from kane.sweep import space_robot_sweep

    # The seed scenario N times (a column at the seed's own value).
    table = {"initial_wz": np.full(args.cases, -0.02)}
    print(f"{args.cases} seed scenarios, load average {os.getloadavg()[0]:.2f}")
    rates = {}
    for rnd in range(args.rounds):
        for label, kind, n in [("rust 1 thread", "rust", 1), ("dask 1 worker", "dask", 1),
                               ("rust 2 threads", "rust", 2), ("dask 2 workers", "dask", 2)]:
            if kind == "rust":
                t0 = time.perf_counter()
                r = run_space_robot_cases(table, threads=n)
                wall = time.perf_counter() - t0
                assert r["status"].count("ok") == args.cases
            else:
                with LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, Client(cluster) as client:
                    # Warm the workers (imports) before the clock starts.
                    client.run(lambda: __import__("kane.models") and None)
                    t0 = time.perf_counter()
                    res = space_robot_sweep(table, client=client, chunk_size=args.chunk_size,
                                            progress=False)
                    wall = time.perf_counter() - t0
                    assert (res["status"] == "ok").all()
            rate = args.cases / wall
            rates.setdefault(label, []).append(rate)
            print(f"round {rnd}: {label:15s} {wall:7.2f} s  {rate:7.1f} cases/s")
    med = {k: float(np.median(v)) for k, v in rates.items()}
    print("medians (cases/s):", {k: round(v, 1) for k, v in med.items()})
    print(f"rust 2 threads / 1 thread: {med['rust 2 threads'] / med['rust 1 thread']:.2f}x")
    print(f"dask 2 workers / 1 worker: {med['dask 2 workers'] / med['dask 1 worker']:.2f}x")
    print(f"rust 2 threads / dask 2 workers: {med['rust 2 threads'] / med['dask 2 workers']:.2f}x")


if __name__ == "__main__":
    main()
