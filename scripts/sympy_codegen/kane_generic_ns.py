#!/usr/bin/env python3
"""Time the crate's generic du/dt of the space robot, for run_interleaved.sh's EXTRA_CMD.

Uses the Python package's in-Rust timing loop ``Model._rust_udot_ns(q, u, tau, n,
repeats)`` (python/src/model.rs: ``n`` calls of ``Model::udot`` at t = 0 on one
workspace, inputs through ``black_box``, no Python in the loop; it returns the
best of ``repeats`` means). Called REPS times with ``repeats = 1``, so each
figure is the mean of CALLS calls, and the median of the REPS figures is
printed as ``RESULT kane_generic median_ns <x>``, the format run_interleaved.sh
reads. The state is the scenario's initial state at t = 0.

The figure is that of whatever build of the package is installed (see
``kane.__file__``), not of the working tree.

Usage: /path/to/python-with-kane kane_generic_ns.py [CALLS [REPS]]  (default 100000 11)
"""

import statistics
import sys

import kane.models as km


def main():
    calls = int(sys.argv[1]) if len(sys.argv) > 1 else 100000
    reps = int(sys.argv[2]) if len(sys.argv) > 2 else 11
    if calls <= 0 or reps <= 0:
        sys.exit("CALLS and REPS must be positive")
    robot = km.space_robot()
    model = robot.model
    y = robot.initial_state()
    q, u = y[:7], y[7:]
    model._rust_udot_ns(q, u, None, max(calls // 10, 1), 1)  # warm-up
    ns = [model._rust_udot_ns(q, u, None, calls, 1) for _ in range(reps)]
    print("kane generic Model::udot (Python package's in-Rust loop), %d calls x %d reps; "
          "ns per call: %s" % (calls, reps, " ".join("%.1f" % v for v in ns)))
    print("kane_generic min %.1f ns   median %.1f ns" % (min(ns), statistics.median(ns)))
    print("RESULT kane_generic median_ns %.2f" % statistics.median(ns))


if __name__ == "__main__":
    main()
