#!/usr/bin/env python3
"""Same-machine, interleaved comparison of kane and Pinocchio on the issue-11
scaling models (a free base carrying a chain of N links, N = 1 ... 64, and
the 4x6 tree): rounds of (Pinocchio header-only -march=native, Pinocchio
linked, kane `cargo bench --bench scaling`), then per-round ratios of the
kane median to Pinocchio's best (the faster of ABA and CRBA + Cholesky, in
either build), and the fitted growth exponent of kane's cost.

Usage (from the crate root, after scripts/pinocchio/build_chains.sh):
    python3 scripts/pinocchio/compare_chains.py [ROUNDS] [PIN_DIR]
Prints the raw outputs and the tables (Markdown) to stdout.
"""
import json, math, os, re, statistics, subprocess, sys

rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 2
pin_dir = sys.argv[2] if len(sys.argv) > 2 else "/tmp"
BINS = [("native", f"{pin_dir}/pin_chains_header_native"), ("linked", f"{pin_dir}/pin_chains_linked")]
BENCH = ["cargo", "bench", "--bench", "scaling", "--", "--warm-up-time", "1", "--measurement-time", "3"]


def sh(cmd):
    print("#####", " ".join(cmd), flush=True)
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    return out


def pinocchio(path):
    out = sh([path, "0.1", "7"])
    print(out, flush=True)
    rows = {}
    for line in out.splitlines():
        m = re.match(r"(chain/\d+|tree/4x6)\s+\d+\s+([\d.]+) ns\s+([\d.]+) ns\s+([\d.]+) ns\s+([\d.]+) ns", line)
        if m:
            rows[m.group(1)] = {"aba": float(m.group(3)), "crba": float(m.group(5))}
    return rows


def kane():
    sh(BENCH)
    rows = {}
    for group in ["udot", "mass_matrix", "articulated_body"]:
        base = f"target/criterion/scaling_{group}"
        if not os.path.isdir(base):
            continue
        for ident in os.listdir(base):
            est = f"{base}/{ident}/new/estimates.json"
            if os.path.exists(est):
                rows[(group, ident)] = json.load(open(est))["median"]["point_estimate"]
    for k in sorted(rows):
        print(f"kane scaling/{k[0]}/{k[1]}: {rows[k]:.1f} ns")
    return rows


print("##### uptime:", subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip())
results = []
for r in range(rounds):
    pin = {name: pinocchio(path) for name, path in BINS}
    results.append((pin, kane()))
    print("##### uptime:", subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip())

models = [f"chain/{n}" for n in (1, 2, 4, 8, 16, 32, 64)] + ["tree/4x6"]
print("\n| N | kane ns | Pinocchio best ns (which) | ratio |")
print("|---|---:|---:|---:|")
for m in models:
    ident = m.split("/")[1] if m.startswith("chain") else "tree4x6"
    ks, ps, ratios, which = [], [], [], []
    for pin, kn in results:
        k = kn[("udot", ident)]
        best = min((pin[b][m][a], f"{a} {b}") for b in pin for a in ("aba", "crba"))
        ks.append(k); ps.append(best[0]); which.append(best[1]); ratios.append(k / best[0])
    label = m.split("/")[1] if m.startswith("chain") else "4x6 tree"
    print(f"| {label} | {statistics.median(ks):.0f} | {statistics.median(ps):.0f} ({', '.join(sorted(set(which)))}) | "
          f"{statistics.median(ratios):.2f} ({min(ratios):.2f}-{max(ratios):.2f}) |")


def slope(ns, ts):
    xs, ys = [math.log(n) for n in ns], [math.log(t) for t in ts]
    mx, my = statistics.mean(xs), statistics.mean(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


long = [n for n in (64, 128, 256, 512, 1024)]
mid = [8, 16, 32, 64]
for label, ns in [("N = 64 ... 1024", long), ("N = 8 ... 64", mid)]:
    ex = [slope(ns, [kn[("udot", str(n))] for n in ns]) for _, kn in results if all(("udot", str(n)) in kn for n in ns)]
    print(f"kane exponent {label}: " + ", ".join(f"{e:.3f}" for e in ex))
for label, ns in [("N = 8 ... 64", mid)]:
    for b in ("native", "linked"):
        ex = [slope(ns, [pin[b][f"chain/{n}"]["aba"] for n in ns]) for pin, _ in results]
        print(f"Pinocchio aba {b} exponent {label}: " + ", ".join(f"{e:.3f}" for e in ex))
print("\ncrossover (kane, both paths, medians over rounds):")
for m in models:
    ident = m.split("/")[1] if m.startswith("chain") else "tree4x6"
    mm = statistics.median(kn[("mass_matrix", ident)] for _, kn in results)
    ab = statistics.median(kn[("articulated_body", ident)] for _, kn in results)
    print(f"  {m}: mass matrix {mm:.0f} ns, articulated body {ab:.0f} ns, ratio {ab / mm:.2f}")
