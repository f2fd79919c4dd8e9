#!/usr/bin/env python3
"""Check the SymPy-generated C du/dt against the crate's and an independent reference.

Compiles space_robot_sympy.c with gcc -O2 -shared -fPIC, loads it through
ctypes and compares space_robot_udot_sympy(t, q, u, udot) with
  1. space_robot_udot_kane.json: the crate's generic du/dt (kane_reference.py),
  2. tests/data/space_robot_udot_reference.csv: the independent Newton-Euler
     formulation of scripts/space_robot_reference.py (not the crate).
The measure per state is max_i |udot_C - udot_ref|_i / max_i |udot_ref|_i;
the check fails if any exceeds TOL. Standard library only.

Usage: python3 scripts/sympy_codegen/check.py [SOURCE.c [FUNCTION]]
(default: the committed space_robot_sympy.c and space_robot_udot_sympy; CC to
change the compiler). Another C du/dt with the same arguments can be checked
the same way, e.g. the crate's generated C, whose function returns -1 or the
index of a failed pivot (any other value than -1 fails the check):
    python3 scripts/sympy_codegen/check.py src/models/space_robot/c/space_robot.c space_robot_udot
"""

import csv
import ctypes
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TOL = 1e-13

Arr7 = ctypes.c_double * 7
Arr6 = ctypes.c_double * 6


def build(tmp, source, function):
    so = os.path.join(tmp, "libspace_robot_sympy.so")
    cc = os.environ.get("CC", "gcc")
    cmd = [cc, "-O2", "-shared", "-fPIC", "-std=c99", "-Wall", "-Werror",
           "-I" + HERE, "-I" + os.path.dirname(os.path.abspath(source)), source, "-o", so, "-lm"]
    subprocess.run(cmd, check=True)
    lib = ctypes.CDLL(so)
    f = getattr(lib, function)
    f.argtypes = [ctypes.c_double, Arr7, Arr6, Arr6]
    # The SymPy function returns nothing; others (the crate's generated C) an int status.
    f.restype = None if function == "space_robot_udot_sympy" else ctypes.c_int
    return f


def udot(f, t, q, u):
    out = Arr6()
    status = f(t, Arr7(*q), Arr6(*u), out)
    if status is not None and status != -1:
        raise RuntimeError("the function reports a failed pivot at speed %d" % status)
    return list(out)


def rel(a, b):
    return max(abs(x - y) for x, y in zip(a, b)) / max(abs(y) for y in b)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        source = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "space_robot_sympy.c")
        function = sys.argv[2] if len(sys.argv) > 2 else "space_robot_udot_sympy"
        print("checking %s of %s" % (function, source))
        f = build(tmp, source, function)
        worst = {}
        ok = True
        data = json.load(open(os.path.join(HERE, "space_robot_udot_kane.json")))
        errs = []
        for c in data["cases"]:
            e = rel(udot(f, c["t"], c["q"], c["u"]), c["udot"])
            errs.append(e)
            ok &= e <= TOL
        worst["kane generic du/dt (space_robot_udot_kane.json)"] = (len(errs), max(errs))
        print("vs the crate's generic du/dt, per state:", " ".join("%.1e" % e for e in errs))
        errs = []
        with open(os.path.join(ROOT, "tests", "data", "space_robot_udot_reference.csv")) as fh:
            rows = list(csv.reader(fh))[1:]
        for r in rows:
            v = [float(x) for x in r]
            t, qa, u, ref = v[0], v[1:5], v[5:11], v[11:17]
            e = rel(udot(f, t, [0.0, 0.0, 0.0] + qa, u), ref)
            errs.append(e)
            ok &= e <= TOL
        worst["independent Newton-Euler (tests/data/space_robot_udot_reference.csv)"] = (
            len(errs), max(errs))
        print("vs the independent Newton-Euler reference, per state:",
              " ".join("%.1e" % e for e in errs))
        for k, (n, e) in worst.items():
            print("%-72s %2d states, max rel. difference %.2e (tolerance %.0e)" % (k, n, e, TOL))
    print("OK" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
