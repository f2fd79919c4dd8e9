#!/usr/bin/env python3
"""Same-machine, interleaved comparison of kane and Pinocchio on the issue-11
scaling models (a free base carrying a chain of N links, N = 1 ... 64, and
the 4x6 tree).

Each round runs, back to back, Pinocchio header-only -march=native,
Pinocchio linked (scripts/pinocchio/chains_aba.cpp, both variants: ABA and
CRBA + Cholesky) and kane's `floating_tree_loop` example on every model,
each with REPS repetitions of BUDGET seconds; a round takes a few seconds,
so the load of a shared machine is about the same for all of it.
Pinocchio's best on a model is the variant (ABA or CRBA + Cholesky, native
or linked build) with the lowest median over the rounds; the ratio of a
round is kane's time over that variant's time in the same round. The table
gives the medians of the times and the median and range of the ratios.

Usage (from the crate root, after scripts/pinocchio/build_chains.sh and
`cargo build --release --example floating_tree_loop`):
    python3 scripts/pinocchio/compare_chains.py [ROUNDS] [BUDGET] [REPS] [PIN_DIR]

Each process reports the median of its REPS repetitions; with STAT=min in
the environment the fastest repetition is used instead, for every program
alike (on a shared machine whose speed switches between modes, the fastest
of a few repetitions is the time of the quiet mode).
"""
import os, re, statistics, subprocess, sys

rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 9
budget = sys.argv[2] if len(sys.argv) > 2 else "0.02"
reps = sys.argv[3] if len(sys.argv) > 3 else "5"
pin_dir = sys.argv[4] if len(sys.argv) > 4 else "/tmp"
use_min = os.environ.get("STAT", "median") == "min"
PIN = {"native": f"{pin_dir}/pin_chains_header_native", "linked": f"{pin_dir}/pin_chains_linked"}
KANE = "target/release/examples/floating_tree_loop"
MODELS = [f"chain/{n}" for n in (1, 2, 4, 8, 16, 32, 64)] + ["tree/4x6"]


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout


def uptime():
    return run(["uptime"]).strip()


def pinocchio(path):
    rows = {}
    for line in run([path, budget, reps]).splitlines():
        m = re.match(r"(\S+)\s+\d+\s+([\d.]+) ns\s+([\d.]+) ns\s+([\d.]+) ns\s+([\d.]+) ns", line)
        if m:
            aba, crba = (m.group(2), m.group(4)) if use_min else (m.group(3), m.group(5))
            rows[m.group(1)] = {"aba": float(aba), "crba+chol": float(crba)}
    return rows


def kane(method):
    rows = {}
    for line in run([KANE, budget, reps, method]).splitlines():
        f = line.split()
        if f and f[0] in MODELS:
            rows[f[0]] = float(f[3] if use_min else f[4])
    return rows


print("per process:", "fastest repetition" if use_min else "median of the repetitions")
print("uptime before:", uptime())
results = []
for r in range(rounds):
    pin = {b: pinocchio(p) for b, p in PIN.items()}
    kn = {m: kane(m) for m in ("auto", "mass_matrix", "articulated_body")}
    results.append((pin, kn))
    print(f"round {r + 1}: {uptime()}", flush=True)
print("uptime after:", uptime())

print("\n| N | kane ns | Pinocchio best ns (variant) | kane / Pinocchio |")
print("|---|---:|---:|---:|")
for m in MODELS:
    variants = [(b, a) for b in PIN for a in ("aba", "crba+chol")]
    b, a = min(variants, key=lambda v: statistics.median(p[v[0]][m][v[1]] for p, _ in results))
    common = f"{a} {b}"
    ks = [kn["auto"][m] for _, kn in results]
    ps = [p[b][m][a] for p, _ in results]
    ratios = [k / x for k, x in zip(ks, ps)]
    label = m.split("/")[1] if m.startswith("chain") else "4x6 tree"
    print(f"| {label} | {statistics.median(ks):.0f} | {statistics.median(ps):.0f} ({common}) | "
          f"{statistics.median(ratios):.2f} ({min(ratios):.2f}-{max(ratios):.2f}) |")

print("\nPinocchio medians per variant (median over rounds), ns:")
for m in MODELS:
    cells = [f"{a} {b} {statistics.median(p[b][m][a] for p, _ in results):.0f}"
             for b in PIN for a in ("aba", "crba+chol")]
    print(f"  {m}: " + ", ".join(cells))

print("\nkane, both paths forced (median over rounds; ratio per round, median):")
for m in MODELS:
    mm = statistics.median(kn["mass_matrix"][m] for _, kn in results)
    ab = statistics.median(kn["articulated_body"][m] for _, kn in results)
    rr = statistics.median(kn["articulated_body"][m] / kn["mass_matrix"][m] for _, kn in results)
    print(f"  {m}: mass matrix {mm:.0f} ns, articulated body {ab:.0f} ns, articulated / mass matrix {rr:.2f}")
