#!/usr/bin/env python3
"""Same-machine ratio kane / Pinocchio of du/dt for every example-robot-data
URDF vendored in tests/data/urdf/example-robot-data, fixed and floating base.

Per robot and base: Pinocchio's model is dumped (urdf_dump.dump: its own URDF
parser, zero gravity) and timed by the urdf_robots_timing.cpp builds of
build_urdf.sh (linked and, when built, header-only -march=native; "best med":
the fastest of ABA, CRBA + sparse Cholesky and CRBA + dense LLT, median of
its repetitions, the faster build); kane's du/dt of the same file is timed by
examples/urdf_udot_loop.rs (the automatic forward dynamics, median of its
repetitions), the two alternating robot by robot. A robot either side
refuses (Pinocchio: a singular mass matrix or an unsupported joint; kane: a
typed error) is listed with the reason, not timed.

Prints one line per robot and base with both times and the ratio, then per
round the largest ratio and every case above 0.7, with `uptime`.

Needs: the binaries of build_urdf.sh in OUT (default /tmp), pin and numpy.
Run:   python3 scripts/pinocchio/urdf_all_ratio.py [ROUNDS]     (default 1)
"""

import glob
import os
import statistics
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
OUT = os.environ.get("OUT", "/tmp")
sys.path.insert(0, HERE)
from urdf_dump import dump  # noqa: E402

BINARIES = [b for b in ["pin_urdf_linked", "pin_urdf_header_native"] if os.path.exists(os.path.join(OUT, b))]
KANE = os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")),
                    "release", "examples", "urdf_udot_loop")


def pinocchio_best(dump_file):
    best = float("inf")
    for binary in BINARIES:
        r = subprocess.run([os.path.join(OUT, binary), "20000", "5", dump_file], capture_output=True, text=True)
        for line in r.stdout.splitlines():
            if line.startswith("pin_") and "|" in line and "FAILED" not in line:
                best = min(best, float(line.split("|")[-1]))
    return best


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 1
    subprocess.run(["cargo", "build", "--release", "--example", "urdf_udot_loop"], cwd=ROOT, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    files = sorted(glob.glob(os.path.join(ROOT, "tests", "data", "urdf", "example-robot-data", "*.urdf")))
    rng = np.random.default_rng(7)
    cases = []
    for path in files:
        for base in ["fixed", "floating"]:
            name = os.path.basename(path)[: -len(".urdf")]
            f = os.path.join(OUT, f"pin_all_{name}_{base}.txt")
            try:
                _, nv = dump(path, base, f, rng)
                cases.append((name, base, path, f, nv))
            except Exception as e:  # Pinocchio's parser refuses the file
                print(f"{name:60s} {base:8s} Pinocchio refused: {e}")
    ratios = {}
    for k in range(rounds):
        print(f"== round {k + 1}: {subprocess.run(['uptime'], capture_output=True, text=True).stdout.strip()}")
        for name, base, path, f, nv in cases:
            pin = pinocchio_best(f)
            r = subprocess.run([KANE, path, base, "20000", "5"], capture_output=True, text=True)
            if r.returncode != 0 or pin == float("inf"):
                lines = r.stderr.strip().splitlines()
                # A panic's message, else the error line, else the exit status.
                why = next((x for x in lines if "panicked" in x), lines[0] if lines else f"exit {r.returncode}")
                if r.returncode == 0:
                    why = "Pinocchio's check failed"
                print(f"{name:60s} {base:8s} not timed: {why}")
                continue
            _, _, nu, med, _ = r.stdout.split()
            if int(nu) != nv:
                print(f"{name:60s} {base:8s} not timed: kane has {nu} speeds, Pinocchio {nv}")
                continue
            ratio = float(med) / pin
            ratios.setdefault((name, base), []).append(ratio)
            print(f"{name:60s} {base:8s} nu {int(nu):3d}  kane {float(med):9.1f} ns  Pinocchio best {pin:9.1f} ns  ratio {ratio:.2f}")
            sys.stdout.flush()
        print(f"   end of round: {subprocess.run(['uptime'], capture_output=True, text=True).stdout.strip()}")
    med = {c: statistics.median(v) for c, v in ratios.items()}
    if not med:
        print("== no case timed")
        return
    worst = max(med, key=med.get)
    print(f"== {len(med)} cases timed; median ratio {statistics.median(med.values()):.2f}; "
          f"largest {med[worst]:.2f} ({worst[0]} {worst[1]})")
    above = sorted((c for c in med if med[c] > 0.7), key=med.get, reverse=True)
    print("   above 0.7: " + (", ".join(f"{c[0]} {c[1]} {med[c]:.2f}" for c in above) if above else "none"))


if __name__ == "__main__":
    main()
