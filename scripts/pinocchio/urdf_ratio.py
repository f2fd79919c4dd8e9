#!/usr/bin/env python3
"""Same-machine ratio kane / Pinocchio for the vendored URDF robots.

Runs ROUNDS rounds of: `cargo bench --bench robots` (short criterion
settings), the linked Pinocchio timing, the header-only -march=native one
(when built); reads kane's criterion medians and Pinocchio's "best med"
column (the faster of ABA, CRBA + sparse Cholesky and CRBA + dense LLT), and
prints, per robot, kane / min(Pinocchio builds) in each round and the median
over rounds, with `uptime` before each round.

Needs the binaries and dumps of build_urdf.sh (OUT, default /tmp).
Run: python3 scripts/pinocchio/urdf_ratio.py [ROUNDS]     (default 3)
"""

import json
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
OUT = os.environ.get("OUT", "/tmp")
CASES = [(r, b) for r in ["panda", "anymal_c", "ur5", "kane_test_tree"] for b in ["fixed", "floating"]]
BINARIES = [b for b in ["pin_urdf_linked", "pin_urdf_header_native"] if os.path.exists(os.path.join(OUT, b))]


def kane_medians():
    subprocess.run(
        ["cargo", "bench", "--bench", "robots", "--", "--warm-up-time", "1", "--measurement-time", "3"],
        cwd=ROOT, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    out = {}
    for r, b in CASES:
        f = os.path.join(ROOT, "target", "criterion", "robots_udot", r, b, "new", "estimates.json")
        out[(r, b)] = json.load(open(f))["median"]["point_estimate"]
    return out


def pinocchio_best(binary):
    dumps = [os.path.join(OUT, f"pin_{r}_{b}.txt") for r, b in CASES]
    text = subprocess.run([os.path.join(OUT, binary), "50000", "7", *dumps], check=True,
                          capture_output=True, text=True).stdout
    out = {}
    for line in text.splitlines():
        if line.startswith("pin_") and "|" in line:
            name = line.split()[0][len("pin_"):-len(".txt")]
            r, b = name.rsplit("_", 1)
            out[(r, b)] = float(line.split("|")[-1])
    return out


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    ratios = {c: [] for c in CASES}
    for k in range(rounds):
        print(f"== round {k + 1}: {subprocess.run(['uptime'], capture_output=True, text=True).stdout.strip()}")
        kane = kane_medians()
        pin = {}
        for binary in BINARIES:
            for c, t in pinocchio_best(binary).items():
                pin[c] = min(pin.get(c, float("inf")), t)
        for c in CASES:
            ratios[c].append(kane[c] / pin[c])
            print(f"{c[0]:15s} {c[1]:9s} kane {kane[c]:8.0f} ns  Pinocchio best {pin[c]:8.0f} ns  ratio {kane[c] / pin[c]:.2f}")
        sys.stdout.flush()
    print(f"== median over {rounds} rounds of kane / Pinocchio (builds: {', '.join(BINARIES)})")
    for c in CASES:
        print(f"{c[0]:15s} {c[1]:9s} {statistics.median(ratios[c]):.2f}   (rounds: {' '.join(f'{x:.2f}' for x in ratios[c])})")


if __name__ == "__main__":
    main()
