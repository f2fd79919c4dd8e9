"""Throughput of kane.sweep with a pure-numpy stand-in func on 1 and 2 LocalCluster workers.

    python python/bench/sweep_throughput.py [--cases 2000] [--chunk-size 50] [--steps 300]

Informative, not a timed test: it prints cases/s for the serial loop over the
same chunks in this process, and for sweeps on 1 and 2 worker processes
(workers started and warmed up before the clock starts), and the 2-vs-1 ratio.
The stand-in is the tests' Van der Pol RK4 (tests/sweep_standin.py).
"""

import argparse
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests"))


def main():
    from distributed import Client, LocalCluster
    from sweep_standin import VanDerPol, make_table

    from kane.sweep import sweep

    p = argparse.ArgumentParser()
    p.add_argument("--cases", type=int, default=2000)
    p.add_argument("--chunk-size", type=int, default=50)
    p.add_argument("--steps", type=int, default=300)
    a = p.parse_args()
    func, table = VanDerPol(steps=a.steps), make_table(a.cases)

    t0 = time.perf_counter()
    for lo in range(0, a.cases, a.chunk_size):
        func({k: v[lo : lo + a.chunk_size].copy() for k, v in table.items()})
    serial = a.cases / (time.perf_counter() - t0)
    print(f"serial loop in-process: {serial:8.1f} cases/s")
    rates = {}
    for workers in (1, 2):
        with (
            LocalCluster(
                n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0"
            ) as cluster,
            Client(cluster) as client,
        ):
            sweep(func, make_table(4 * workers), client=client, chunk_size=2, progress=False)
            t0 = time.perf_counter()
            res = sweep(func, table, client=client, chunk_size=a.chunk_size, progress=False)
            rates[workers] = a.cases / (time.perf_counter() - t0)
            assert (res["status"] == "ok").all()
        print(f"sweep on {workers} worker(s):   {rates[workers]:8.1f} cases/s")
    load = os.getloadavg()[0]
    print(f"2 workers / 1 worker:   {rates[2] / rates[1]:.2f}x   (load average {load:.1f})")


if __name__ == "__main__":
    main()
