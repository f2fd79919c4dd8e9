"""Reference values of sin x and cos x to 60 significant digits (mpmath) for
tests/trig.rs, the check of kane::codegen::{sin, cos, sin_cos} (src/math/trig.rs).

Each value is stored as the nearest double `rn` and the rest `lo` = exact −
rn rounded to a double, so the test measures its error in ulps of the
exact value without extended precision. Arguments: uniform on |x| ≤ π/4
and on |x| ≤ 100, log-uniform magnitudes from 1e-300 to 1.6e6 (the
reduced range) and beyond to 1e300 (the platform's reduction), the double
nearest k·π/2 and its neighbours for k up to 250 and 250 random k up to 10⁶ (the cancelling
reductions), and 0, −0, the smallest subnormal, π/4's neighbours.

Run: python3 scripts/trig_reference.py (needs mpmath; a few seconds);
writes tests/data/trig_reference.json.
"""
import json
import math
import pathlib
import random

import mpmath

mpmath.mp.dps = 60


def split(v):
    rn = float(v)
    lo = float(v - mpmath.mpf(rn))
    return rn, lo


def main():
    rng = random.Random(20261224)
    xs = [0.0, -0.0, 5e-324, -5e-324, 2.2250738585072014e-308, 1e-8, -1e-8]
    p4 = math.pi / 4
    xs += [p4, math.nextafter(p4, 1), math.nextafter(p4, 0), -p4]
    xs += [rng.uniform(-p4, p4) for _ in range(1000)]
    xs += [rng.uniform(-100, 100) for _ in range(1000)]
    for _ in range(1000):
        xs.append(rng.choice([-1, 1]) * 10 ** rng.uniform(-300, math.log10(1.6e6)))
    for _ in range(200):
        xs.append(rng.choice([-1, 1]) * 10 ** rng.uniform(math.log10(1.7e6), 300))
    ks = list(range(1, 251)) + [rng.randrange(1, 1_000_000) for _ in range(250)]
    for k in ks:
        near = float(mpmath.mpf(k) * mpmath.pi / 2)
        xs += [near, math.nextafter(near, math.inf), math.nextafter(near, -math.inf), -near]
    rows = []
    for x in xs:
        mx = mpmath.mpf(x)
        s, c = split(mpmath.sin(mx)), split(mpmath.cos(mx))
        rows.append([x, s[0], s[1], c[0], c[1]])
    out = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data" / "trig_reference.json"
    out.write_text(json.dumps({
        "source": "scripts/trig_reference.py (mpmath %s, 60 digits)" % mpmath.__version__,
        "columns": ["x", "sin_rn", "sin_lo", "cos_rn", "cos_lo"],
        "rows": rows,
    }))
    print(len(rows), "rows ->", out)


if __name__ == "__main__":
    main()
