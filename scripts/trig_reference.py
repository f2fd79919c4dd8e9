"""Reference values of sin x and cos x to 60 significant digits (mpmath) for
tests/trig.rs, the check of kane::codegen::{sin, cos, sin_cos} (src/math/trig.rs).

Each value is stored as the nearest double `rn` and the rest `lo` = exact −
rn rounded to a double, so the test measures its error in ulps of the
exact value without extended precision. Arguments: uniform on |x| ≤ π/4
and on |x| ≤ 100, log-uniform magnitudes from 1e-300 to 1.6e6 (the
reduced range) and beyond to 1e300 (the platform's reduction), the double
nearest k·π/2 and its neighbours for k up to 250 and 250 random k up to 10⁶ (the cancelling
reductions), and 0, −0, the smallest subnormal, π/4's neighbours, ±2⁻²⁷ (the
kernel's `TINY`).

Arguments for each branch of the reduction (found by a cargo-mutants run:
without them a reduction lacking its third round, or with a sign flipped in
its second, still passed):

- the third round (x within 2⁻⁴⁹ |x| of a multiple of π/2): in each binade
  [2^e, 2^(e+1)), e = 0..20, the 6 doubles nearest a multiple of π/2, found
  exactly by integer arithmetic on π/2 to 160 bits (the closest, x =
  1285231.8377688916, is 1.4e-22 |x| from 818204·π/2; with two rounds the
  reduced argument of 413441.44719405076 is 1.06 ulp off);
- the second round alone (2⁻⁴⁹ |x| ≤ |r| < 2⁻¹⁶ |x|): the double nearest
  k·π/2, k = 1..20, moved by ±2^j ulps, j = 4, 8, …, 32; and 1000 uniform
  on 5·10⁴ ≤ |x| < 1647099, where |r| ≤ π/4 < 2⁻¹⁶ |x| always takes it with
  |r| up to π/4 (the kernels' use of the tail y₁ is then tested too).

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


def nearest_multiples_of_half_pi(per_binade=6):
    """In each binade [2^e, 2^(e+1)), e = 0..20 (below the reduced range's
    bound 1647099), the `per_binade` doubles x = m·2^(e−52) nearest a
    multiple k·π/2, and their negatives: |m − k·c| with c = π/2·2^(52−e) is
    the distance of k·c to the nearest integer, computed for every k of the
    binade from c to 160 bits (exact integer arithmetic)."""
    bits = 160
    mask, half = (1 << bits) - 1, 1 << (bits - 1)
    pio2 = mpmath.pi / 2
    xs = []
    for e in range(0, 21):
        c = pio2 * mpmath.mpf(2) ** (52 - e)
        c_fixed = int(mpmath.floor(c * mpmath.mpf(2) ** bits))
        lo = int(mpmath.ceil(mpmath.mpf(2) ** e / pio2))
        hi = int(mpmath.floor(min(mpmath.mpf(2) ** (e + 1), mpmath.mpf(1647099)) / pio2))
        dist = []
        for k in range(lo, hi + 1):
            frac = (k * c_fixed) & mask
            dist.append((min(frac, (1 << bits) - frac), k))
        for _, k in sorted(dist)[:per_binade]:
            m = int(mpmath.nint(k * c))
            x = float(mpmath.mpf(m) * mpmath.mpf(2) ** (e - 52))
            assert x == m * 2.0 ** (e - 52) and 2.0**e <= x < 2.0 ** (e + 1)
            xs += [x, -x]
    return xs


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
    xs += [2.0**-27, -(2.0**-27)]
    xs += nearest_multiples_of_half_pi()
    for k in range(1, 21):
        near = float(mpmath.mpf(k) * mpmath.pi / 2)
        for j in range(4, 33, 4):
            xs += [near + 2.0**j * math.ulp(near), near - 2.0**j * math.ulp(near)]
    xs += [rng.choice([-1, 1]) * rng.uniform(5e4, 1647099.0) for _ in range(1000)]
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
