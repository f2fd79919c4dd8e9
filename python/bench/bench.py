#!/usr/bin/env python3
"""Benchmarks of the kane Python package, interleaved in one process.

1. Per call: ``m.udot(q, u, tau=tau)`` against ``pinocchio.aba(model, data, q,
   v, tau)`` on UR5 and Panda (target: kane <= 0.5x Pinocchio's time).
2. The binding's own cost: the Python call minus the same Rust call timed
   inside the extension (``Model._rust_udot_ns``, the workspace call on
   slices, no Python) (target <= 0.3 us).
3. ``udot_batch`` on 100,000 Panda states against a Python loop over
   ``m.udot`` (target >= 20x), and with 2 threads against 1 (target >= 1.6x);
   and the batch's floor, the Rust calls alone on the same rows
   (``Model._rust_udot_rows_ns``): the loop can be at most (loop / floor)
   times slower than a 1-thread batch, whatever the binding does.

Per-call figures are the best of BURSTS interleaved bursts of BURST calls
(a burst of ~2 ms fits in one scheduler slice, so the best one is the least
disturbed by other load on the machine); the Rust call is timed the same way
inside the extension. Batch figures are the best of ROUNDS rounds. Pinocchio is optional
(``pip install pin``); without it the comparison is skipped.

Run:  python python/bench/bench.py
"""

import os
import time

import numpy as np

import kane

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
URDF = os.path.join(ROOT, "tests", "data", "urdf")
ROBOTS = [("UR5", "ur5/ur5.urdf"), ("Panda", "panda/panda.urdf")]
ROUNDS = int(os.environ.get("KANE_BENCH_ROUNDS", "3"))
BURSTS = int(os.environ.get("KANE_BENCH_BURSTS", "300"))
BURST = int(os.environ.get("KANE_BENCH_BURST", "500"))
BATCH = int(os.environ.get("KANE_BENCH_BATCH", "100000"))

try:
    import pinocchio as pin
except ImportError:  # pragma: no cover
    pin = None


def per_call(f, n):
    t0 = time.perf_counter()
    for _ in range(n):
        f()
    return (time.perf_counter() - t0) / n


def main():
    rng = np.random.default_rng(0)
    print(f"kane {kane.__version__}; pinocchio {pin.__version__ if pin else 'not installed'}; "
          f"{os.cpu_count()} CPUs; per call: best of {BURSTS} interleaved bursts of {BURST} calls")
    for label, rel in ROBOTS:
        path = os.path.join(URDF, rel)
        m = kane.load_urdf(path, joint_dynamics="ignore", mimic="independent")
        q = rng.uniform(-1, 1, m.nq)
        u = rng.uniform(-1, 1, m.nu)
        tau = rng.uniform(-5, 5, m.nu)
        if pin:
            pm = pin.buildModelFromUrdf(path)
            pm.gravity.linear = np.array([0.0, 0.0, -9.81])
            data = pm.createData()
            assert pm.nq == m.nq and pm.nv == m.nu
            a = pin.aba(pm, data, q, u, tau)
            err = np.max(np.abs(a - m.udot(q, u, tau=tau))) / max(1.0, np.max(np.abs(a)))
            assert err < 1e-10, err
        out = np.empty(m.nu)
        probe = m._udot_binding_probe
        calls = {
            "kane": lambda: m.udot(q, u, tau=tau),
            "out": lambda: m.udot(q, u, tau=tau, out=out),
            "harness": lambda: None,
            "parse": lambda: probe(q, u, tau=tau),
            "stage0": lambda: probe(q, u, tau=tau, stage=0),
            "read": lambda: probe(q, u, tau=tau, stage=1),
            "alloc": lambda: probe(q, u, tau=tau, stage=2),
        }
        if pin:
            calls["pin"] = lambda: pin.aba(pm, data, q, u, tau)
        best = {k: 1e9 for k in list(calls) + ["rust"]}
        for _ in range(BURSTS):
            for k, f in calls.items():
                best[k] = min(best[k], per_call(f, BURST))
            best["rust"] = min(best["rust"], m._rust_udot_ns(q, u, tau, BURST, 1) * 1e-9)
        k, r = best["kane"] * 1e6, best["rust"] * 1e6
        o = best["out"] * 1e6
        line = f"{label:6s} m.udot {k:6.2f} us | Rust call {r:6.2f} us | binding overhead {k - r:5.2f} us"
        if pin:
            p = best["pin"] * 1e6
            line += f" | pin.aba {p:6.2f} us | kane/pin {k / p:4.2f}x"
        print(line)
        line = f"       with out=: {o:6.2f} us | binding overhead {o - r:5.2f} us"
        if pin:
            line += f" | kane/pin {o / p:4.2f}x"
        print(line)
        # Where the overhead goes: the timing loop itself, the call with its
        # argument parsing (stage 0), reading the inputs and taking the
        # workspace (1), allocating the result (2); the rest is the Rust call
        # running slower between Python calls than in a tight Rust loop.
        # (Stages 1 and 2 pass `stage=` too: they are compared with stage 0
        # passed the same way.)
        h, a0, s0, a1, a2 = (best[x] * 1e6 for x in ("harness", "parse", "stage0", "read", "alloc"))
        own = (a0 - h) + (a1 - s0) + (a2 - a1)
        print(f"       overhead account: timing loop {h:4.2f} | call + parsing {a0 - h:4.2f} | "
              f"inputs + workspace {a1 - s0:4.2f} | result array {a2 - a1:4.2f} | "
              f"the Rust call slower from Python {k - r - own - h:4.2f} us")

    m = kane.load_urdf(os.path.join(URDF, "panda/panda.urdf"), joint_dynamics="ignore",
                       mimic="independent")
    Q = rng.uniform(-1, 1, (BATCH, m.nq))
    U = rng.uniform(-1, 1, (BATCH, m.nu))
    TAU = rng.uniform(-5, 5, (BATCH, m.nu))
    best = {"loop": 1e9, 1: 1e9, 2: 1e9}
    cpu = {"loop": 1e9, 1: 1e9, 2: 1e9}
    for _ in range(ROUNDS):
        t0, c0 = time.perf_counter(), time.process_time()
        for i in range(BATCH):
            m.udot(Q[i], U[i], tau=TAU[i])
        best["loop"] = min(best["loop"], time.perf_counter() - t0)
        cpu["loop"] = min(cpu["loop"], time.process_time() - c0)
        for threads in (1, 2):
            t0, c0 = time.perf_counter(), time.process_time()
            m.udot_batch(Q, U, TAU=TAU, threads=threads)
            best[threads] = min(best[threads], time.perf_counter() - t0)
            cpu[threads] = min(cpu[threads], time.process_time() - c0)
    print(f"Panda, {BATCH} states: Python loop {best['loop'] * 1e3:7.1f} ms | "
          f"udot_batch 1 thread {best[1] * 1e3:6.1f} ms ({best['loop'] / best[1]:4.1f}x the loop) | "
          f"2 threads {best[2] * 1e3:6.1f} ms ({best['loop'] / best[2]:4.1f}x the loop, "
          f"{best[1] / best[2]:4.2f}x 1 thread)")
    # Why the batch cannot be 20x the loop: its floor is the Rust call on
    # each row (one workspace, no threads), measured here on the same rows,
    # and on one state repeated (the conditions of the per-call figure).
    rows = m._rust_udot_rows_ns(Q, U, TAU, ROUNDS) * 1e-9 * BATCH
    Q1, U1, T1 = (np.repeat(X[:1], BATCH, axis=0) for X in (Q, U, TAU))
    rows1 = m._rust_udot_rows_ns(Q1, U1, T1, ROUNDS) * 1e-9 * BATCH
    # The floor in CPU time, copies of Q, U, TAU included as in the batch
    # (robust to other load on the machine, as the CPU times above).
    cpu_rows = cpu_rows1 = 1e9
    for _ in range(ROUNDS):
        c0 = time.process_time()
        m._rust_udot_rows_ns(Q, U, TAU, 1)
        c1 = time.process_time()
        m._rust_udot_rows_ns(Q1, U1, T1, 1)
        cpu_rows = min(cpu_rows, c1 - c0)
        cpu_rows1 = min(cpu_rows1, time.process_time() - c1)
    n = BATCH
    print(f"  per state, CPU time: loop {cpu['loop'] / n * 1e6:.2f} us | batch 1 thread "
          f"{cpu[1] / n * 1e6:.2f} us | 2 threads {cpu[2] / n * 1e6:.2f} us (both threads) | "
          f"floor {cpu_rows / n * 1e6:.2f} us (one state repeated {cpu_rows1 / n * 1e6:.2f} us)")
    print(f"  floor: the Rust calls alone on these rows {rows * 1e3:6.1f} ms "
          f"({rows / BATCH * 1e6:.2f} us/row; on one state repeated {rows1 / BATCH * 1e6:.2f} us/row): "
          f"the loop / this floor = {best['loop'] / rows:4.1f}x at 1 thread, "
          f"{best['loop'] / rows * 2:4.1f}x with 2 perfect threads; "
          f"1-thread batch / floor = {best[1] / rows:4.2f}")
    print(f"  CPU time (all threads; the wall times above include waiting for cores "
          f"when the machine is loaded): loop {cpu['loop'] * 1e3:.1f} ms, "
          f"1 thread {cpu[1] * 1e3:.1f} ms, 2 threads {cpu[2] * 1e3:.1f} ms; "
          f"load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
