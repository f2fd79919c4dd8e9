#!/usr/bin/env python3
"""An independent implementation of MATLAB's ode45 as /shared/ODE45.md
describes it (Dormand-Prince 5(4), max-norm error with threshold =
AbsTol/RelTol, MATLAB's step-size rules and initial step, MaxStep = a tenth
of the span, output with Refine = 4 through ntrp45), written from that text
with numpy, to check kane's `Ode45` step by step.

Writes tests/data/ode45_reference.json: for each case, every output row
(t, y) with Refine = 4, the accepted step sizes, and the counts of
accepted/rejected steps and function evaluations.

Usage (from the repository root):
    pip install numpy
    python3 scripts/ode45_reference.py
"""

import json

import numpy as np

# Dormand-Prince 5(4) tableau (Dormand & Prince 1980).
C = np.array([0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1, 1])
A = [
    [],
    [1 / 5],
    [3 / 40, 9 / 40],
    [44 / 45, -56 / 15, 32 / 9],
    [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729],
    [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
    [35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
]
B5 = np.array([35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0])
# E = b5 - b4 on the 7 stages (ODE45.md).
E = np.array([71 / 57600, 0, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40])
# ntrp45's BI, rows = stages, columns = sigma, sigma^2, sigma^3, sigma^4.
BI = np.array([
    [1, -183 / 64, 37 / 12, -145 / 128],
    [0, 0, 0, 0],
    [0, 1500 / 371, -1000 / 159, 1000 / 371],
    [0, -125 / 32, 125 / 12, -375 / 64],
    [0, 9477 / 3392, -729 / 106, 25515 / 6784],
    [0, -11 / 7, 11 / 3, -55 / 28],
    [0, 3 / 2, -4, 5 / 2],
])


def ode45(f, t0, tf, y0, rtol, atol, refine=4):
    y = np.array(y0, dtype=float)
    pw = 1 / 5
    threshold = atol / rtol
    tdir = np.sign(tf - t0)
    htspan = abs(tf - t0)
    hmax = 0.1 * htspan
    nfev = 0

    def fun(t, y):
        nonlocal nfev
        nfev += 1
        return np.array(f(t, y), dtype=float)

    t = t0
    f0 = fun(t, y)
    hmin = 16 * np.spacing(abs(t))
    absh = min(hmax, htspan)
    rh = np.max(np.abs(f0) / np.maximum(np.abs(y), threshold)) / (0.8 * rtol ** pw)
    if absh * rh > 1:
        absh = 1 / rh
    absh = max(absh, hmin)

    K = np.zeros((7, len(y)))
    K[0] = f0
    rows_t, rows_y, steps = [t], [y.copy()], []
    accepted = rejected = 0
    done = False
    while not done:
        hmin = 16 * np.spacing(abs(t))
        absh = min(hmax, max(hmin, absh))
        h = tdir * absh
        if 1.1 * absh >= abs(tf - t):
            h = tf - t
            absh = abs(h)
            done = True
        nofailed = True
        while True:
            tnew = tf if done else t + h
            h = tnew - t  # "purify" h
            for s in range(1, 6):
                K[s] = fun(t + C[s] * h, y + h * (np.array(A[s]) @ K[:s]))
            ynew = y + h * (B5[:6] @ K[:6])
            K[6] = fun(tnew, ynew)
            err = absh * np.max(np.abs(E @ K) / np.maximum(np.maximum(np.abs(y), np.abs(ynew)), threshold))
            if err > rtol:
                rejected += 1
                if absh <= hmin:
                    raise RuntimeError(f"step size too small at t = {t}")
                if nofailed:
                    nofailed = False
                    absh = max(hmin, absh * max(0.1, 0.8 * (rtol / err) ** pw))
                else:
                    absh = max(hmin, 0.5 * absh)
                h = tdir * absh
                done = False
                continue
            break
        accepted += 1
        steps.append(h)
        for k in range(1, refine):
            sigma = k / refine
            rows_t.append(t + h * sigma)
            powers = np.array([sigma, sigma ** 2, sigma ** 3, sigma ** 4])
            rows_y.append(y + h * (K.T @ (BI @ powers)))
        rows_t.append(tnew)
        rows_y.append(ynew.copy())
        if nofailed:
            temp = 1.25 * (err / rtol) ** pw
            absh = absh / temp if temp > 0.2 else 5 * absh
        t = tnew
        y = ynew
        K[0] = K[6]
    return {
        "accepted_steps": accepted,
        "rejected_steps": rejected,
        "nfev": nfev,
        "steps": [float(v) for v in steps],
        "t": [float(v) for v in rows_t],
        "y": [[float(v) for v in r] for r in rows_y],
    }


MU = 0.012277471
T_ARENSTORF = 17.0652165601579625588917206249
Y0_ARENSTORF = [0.994, 0.0, 0.0, -2.00158510637908252240537862224]


def arenstorf(_t, y):
    mu1 = 1.0 - MU
    d1 = ((y[0] + MU) ** 2 + y[1] ** 2) ** 1.5
    d2 = ((y[0] - mu1) ** 2 + y[1] ** 2) ** 1.5
    return [
        y[2],
        y[3],
        y[0] + 2.0 * y[3] - mu1 * (y[0] + MU) / d1 - MU * (y[0] - mu1) / d2,
        y[1] - 2.0 * y[2] - mu1 * y[1] / d1 - MU * y[1] / d2,
    ]


def van_der_pol(_t, y):
    return [y[1], (1 - y[0] ** 2) * y[1] - y[0]]


def main():
    cases = [
        ("arenstorf", arenstorf, 0.0, T_ARENSTORF, Y0_ARENSTORF, 1e-8, 1e-10),
        ("van_der_pol", van_der_pol, 0.0, 20.0, [2.0, 0.0], 1e-3, 1e-6),
        ("van_der_pol_backward", van_der_pol, 20.0, 0.0, [2.0, 0.0], 1e-6, 1e-8),
    ]
    out = {"source": "scripts/ode45_reference.py (ODE45.md in numpy)", "cases": []}
    for name, f, t0, tf, y0, rtol, atol in cases:
        r = ode45(f, t0, tf, y0, rtol, atol)
        print(f"{name}: {r['accepted_steps']} steps, {r['rejected_steps']} rejected, "
              f"{r['nfev']} evaluations, {len(r['t'])} rows")
        out["cases"].append({"name": name, "t0": t0, "tf": tf, "y0": y0, "rtol": rtol,
                             "atol": atol, **r})
    with open("tests/data/ode45_reference.json", "w") as fh:
        json.dump(out, fh)
        fh.write("\n")


if __name__ == "__main__":
    main()
