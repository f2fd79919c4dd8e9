#!/usr/bin/env bash
# The declared minimum supported Rust version (`rust-version` in Cargo.toml),
# checked three ways:
#  1. every package in the dependency graph (workspace members and every
#     dependency, dev and build ones included) declares a rust-version no
#     newer than ours: a dependency that needs a newer compiler makes our
#     declaration false however our own code is written;
#  2. clippy's `incompatible_msrv` lint, denied, over all targets: no use of
#     a standard-library item stabilized after the declared version;
#  3. a real build with that toolchain when it is installed. A fresh machine
#     has one toolchain and cannot download another, so this step says
#     SKIPPED, loudly, when the toolchain is absent.
set -euo pipefail
cd "$(dirname "$0")/.."

msrv="$(sed -n 's/^rust-version *= *"\([0-9.]*\)".*/\1/p' Cargo.toml | head -n 1)"
[ -n "$msrv" ] || { echo "msrv: no rust-version in Cargo.toml"; exit 1; }
echo "msrv: declared rust-version $msrv"

cargo metadata --format-version 1 --locked | python3 -c '
import json, sys
msrv = tuple(int(x) for x in sys.argv[1].split(".")[:2])
meta = json.load(sys.stdin)
newer = []
for p in meta["packages"]:
    v = p.get("rust_version")
    if v and tuple(int(x) for x in v.split(".")[:2]) > msrv:
        newer.append("%s %s needs Rust %s" % (p["name"], p["version"], v))
if newer:
    print("msrv: these packages need a newer Rust than the declared", sys.argv[1])
    print("\n".join("  " + n for n in newer))
    sys.exit(1)
print("msrv: all %d packages of the graph declare Rust %s or older" % (len(meta["packages"]), sys.argv[1]))
' "$msrv"

cargo clippy --workspace --all-targets --all-features -- -D clippy::incompatible_msrv

if command -v rustup >/dev/null 2>&1 && rustup toolchain list | grep -q "^$msrv"; then
    cargo "+$msrv" check --workspace --all-targets
else
    echo "msrv: SKIPPED the build with Rust $msrv: that toolchain is not installed and cannot be fetched here"
fi
