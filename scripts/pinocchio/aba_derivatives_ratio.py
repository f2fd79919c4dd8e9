#!/usr/bin/env python3
"""Same-machine ratio kane / Pinocchio for the derivatives of the forward
dynamics (`Model::udot_derivatives` against `computeABADerivatives`).

Runs ROUNDS rounds of: `cargo bench --bench derivatives` (short criterion
settings, `derivatives/udot_derivatives/`), the linked Pinocchio timing and
the header-only -march=native one (aba_derivatives_timing.cpp, built by
build_aba_derivatives.sh); reads kane's criterion medians and Pinocchio's
medians, and prints per model kane / min(Pinocchio builds) in each round and
the median over rounds, with `uptime` before and after each round. Every
model has g = (0, 0, -9.81).

Needs the binaries and dumps of build_aba_derivatives.sh (OUT, default /tmp).
Run: python3 scripts/pinocchio/aba_derivatives_ratio.py [ROUNDS]     (default 3)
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
BINARIES = [b for b in ["pin_aba_derivatives_linked", "pin_aba_derivatives_header_native"]
            if os.path.exists(os.path.join(OUT, b))]


def uptime():
    return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()


def kane_medians():
    pattern = "derivatives/udot_derivatives/(" + "|".join(MODELS) + ")$"
    subprocess.run(
        ["cargo", "bench", "--bench", "derivatives", "--", pattern,
         "--warm-up-time", "1", "--measurement-time", "3"],
        cwd=ROOT, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    out = {}
    for m in MODELS:
        f = os.path.join(ROOT, "target", "criterion", "derivatives", "udot_derivatives", m, "new",
                         "estimates.json")
        out[m] = json.load(open(f))["median"]["point_estimate"]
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
        name = head.split()[0]
        name = name[len("pin_"):-len(".txt")] if name.startswith("pin_") else name
        out[name] = float(times.split()[1])
    return out


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    ratios = {m: [] for m in MODELS}
    for k in range(rounds):
        print(f"== round {k + 1}: {uptime()}")
        kane = kane_medians()
        pin = {}
        for binary in BINARIES:
            for m, t in pinocchio_medians(binary).items():
                print(f"   {binary:36s} {m:18s} {t:10.0f} ns")
                pin[m] = min(pin.get(m, float("inf")), t)
        for m in MODELS:
            ratios[m].append(kane[m] / pin[m])
            print(f"{m:18s} kane {kane[m]:9.0f} ns  Pinocchio best {pin[m]:9.0f} ns  ratio {kane[m] / pin[m]:.2f}")
        print(f"   end of round: {uptime()}")
        sys.stdout.flush()
    print(f"== median over {rounds} rounds of kane udot_derivatives / Pinocchio computeABADerivatives "
          f"(builds: {', '.join(BINARIES)})")
    for m in MODELS:
        print(f"{m:18s} {statistics.median(ratios[m]):.2f}   (rounds: {' '.join(f'{x:.2f}' for x in ratios[m])})")


if __name__ == "__main__":
    main()
