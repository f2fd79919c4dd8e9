"""The stand-in func of the kane.sweep tests and benchmark (pure numpy, picklable).

It lives in its own module, imported by a plain name from this directory (the
tests put it on sys.path before the cluster starts), so that the worker
processes unpickle it whatever pytest's import mode.

The func integrates Van der Pol oscillators with fixed-step RK4 in numpy,
vectorized over the chunk. It uses only +, -, * (correctly rounded per
element whatever the array length or SIMD path), so a case's result does not
depend on which chunk it is in.
"""

import os
import signal
import time
import uuid

import numpy as np

N_CASES = 200  # the tests' sweep size


class VanDerPol:
    """x'' = mu (1 - x^2) x' - x, RK4 with `steps` steps of `dt`; one row per case.

    Cases with mu < 0 are refused per case (status "error"). With
    `counter_dir`, each call leaves a file `<first seed>-<pid>-<random>` there
    on entry (so a call killed mid-chunk is counted); `sleep` makes a chunk
    slow enough to be killed in flight. A chunk containing the seed `explode`
    raises; one containing the seed `suicide` kills its worker process.
    """

    def __init__(self, steps=200, dt=0.01, sleep=0.0, counter_dir=None, explode=None, suicide=None):
        self.steps, self.dt, self.sleep = steps, dt, sleep
        self.counter_dir, self.explode, self.suicide = counter_dir, explode, suicide

    def __call__(self, chunk):
        seed = chunk["seed"]
        if self.counter_dir is not None:
            name = f"{int(seed[0])}-{os.getpid()}-{uuid.uuid4().hex}"
            open(os.path.join(self.counter_dir, name), "w").close()
        if self.explode is not None and self.explode in seed:
            raise ValueError(f"chunk with seed {self.explode} exploded")
        if self.suicide is not None and self.suicide in seed:
            os.kill(os.getpid(), signal.SIGKILL)  # as a segfault in compiled code would
        time.sleep(self.sleep)
        mu, x, v = chunk["mu"], chunk["x0"].copy(), chunk["v0"].copy()
        h = self.dt

        def f(x, v):
            return v, mu * (1.0 - x * x) * v - x

        for _ in range(self.steps):
            k1x, k1v = f(x, v)
            k2x, k2v = f(x + 0.5 * h * k1x, v + 0.5 * h * k1v)
            k3x, k3v = f(x + 0.5 * h * k2x, v + 0.5 * h * k2v)
            k4x, k4v = f(x + h * k3x, v + h * k3v)
            x = x + (h / 6.0) * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
            v = v + (h / 6.0) * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
        bad = mu < 0
        x[bad], v[bad] = np.nan, np.nan
        error = np.where(bad, "mu must be non-negative", "")
        return {"x_end": x, "v_end": v, "energy_end": 0.5 * (x * x + v * v), "error": error}


def make_table(n=N_CASES, seed=1):
    rng = np.random.default_rng(seed)
    return {
        "seed": np.arange(n, dtype=np.int64),
        "mu": rng.uniform(0.1, 2.0, n),
        "x0": rng.uniform(-2.0, 2.0, n),
        "v0": rng.uniform(-2.0, 2.0, n),
    }


def mixed_objects(chunk):
    """Results Arrow cannot hold (bare Python objects) for the chunk starting at seed 10."""
    n = len(chunk["seed"])
    if chunk["seed"][0] == 10:
        return {"y": np.array([object()] * n, dtype=object)}
    return {"y": chunk["mu"] * 2.0}
