#!/usr/bin/env python3
"""Same-machine ratio kane / Pinocchio for inverse dynamics (rnea).

Runs ROUNDS rounds of: `cargo bench --bench inverse_dynamics` (short
criterion settings, group `inverse_dynamics`), the linked Pinocchio timing
and the header-only -march=native one (rnea_timing.cpp, built by
build_rnea.sh); reads kane's criterion medians and Pinocchio's medians, and
prints per model and gravity kane / min(Pinocchio builds) in each round and
the median over rounds, with `uptime` before each round.

Needs the binaries and dumps of build_rnea.sh (OUT, default /tmp).
Run: python3 scripts/pinocchio/rnea_ratio.py [ROUNDS]     (default 3)
"""

import json
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
OUT = os.environ.get("OUT", "/tmp")
MODELS = ["panda_fixed", "panda_floating", "anymal_c_fixed", "anymal_c_floating", "chain64"]
GRAVITIES = [("g0", "0.00"), ("g9.81", "-9.81")]
CASES = [(m, g) for m in MODELS for g, _ in GRAVITIES]
BINARIES = [b for b in ["pin_rnea_linked", "pin_rnea_header_native"] if os.path.exists(os.path.join(OUT, b))]


def kane_medians():
    subprocess.run(
        ["cargo", "bench", "--bench", "inverse_dynamics", "--", "inverse_dynamics/",
         "--warm-up-time", "1", "--measurement-time", "3"],
        cwd=ROOT, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    out = {}
    for m, g in CASES:
        f = os.path.join(ROOT, "target", "criterion", "inverse_dynamics", f"{m}_{g}", "new", "estimates.json")
        out[(m, g)] = json.load(open(f))["median"]["point_estimate"]
    return out


def pinocchio_medians(binary):
    dumps = [os.path.join(OUT, f"pin_{m}.txt") for m in MODELS if m != "chain64"]
    text = subprocess.run([os.path.join(OUT, binary), "0.1", "7", *dumps], check=True,
                          capture_output=True, text=True).stdout
    out = {}
    for line in text.splitlines():
        if "|" not in line or line.startswith("model"):
            continue
        head, times = line.split("|")
        name, gz = head.split()[0], head.split()[1]
        name = name[len("pin_"):-len(".txt")] if name.startswith("pin_") else name
        g = next(label for label, z in GRAVITIES if z == gz)
        out[(name, g)] = float(times.split()[1])
    return out


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    ratios = {c: [] for c in CASES}
    for k in range(rounds):
        print(f"== round {k + 1}: {subprocess.run(['uptime'], capture_output=True, text=True).stdout.strip()}")
        kane = kane_medians()
        pin = {}
        for binary in BINARIES:
            for c, t in pinocchio_medians(binary).items():
                pin[c] = min(pin.get(c, float("inf")), t)
        for c in CASES:
            ratios[c].append(kane[c] / pin[c])
            print(f"{c[0]:18s} {c[1]:6s} kane {kane[c]:8.0f} ns  Pinocchio best {pin[c]:8.0f} ns  ratio {kane[c] / pin[c]:.2f}")
        print(f"   end of round: {subprocess.run(['uptime'], capture_output=True, text=True).stdout.strip()}")
        sys.stdout.flush()
    print(f"== median over {rounds} rounds of kane / Pinocchio rnea (builds: {', '.join(BINARIES)})")
    for c in CASES:
        print(f"{c[0]:18s} {c[1]:6s} {statistics.median(ratios[c]):.2f}   (rounds: {' '.join(f'{x:.2f}' for x in ratios[c])})")


if __name__ == "__main__":
    main()
