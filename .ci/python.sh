#!/usr/bin/env bash
# CI for the Python package (python/, issue 21): a fresh virtual environment
# in a temporary directory, the README's install command `pip install
# ./python` (timed; it builds the extension with maturin from PyPI and the
# Rust toolchain, nothing else), the test requirements, the pytest suite and
# the stub check (`python -m mypy.stubtest kane`).
#
# The comparison with Pinocchio runs from the committed reference
# (python/tests/data/pinocchio_reference.json) in every run; the live
# comparison against the `pin` package is opt-in (KANE_CI_PINOCCHIO=1), as
# its wheels and their dependencies are a large download.
set -euo pipefail
cd "$(dirname "$0")/.."
PY="${PYTHON:-python3}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
t0=$(date +%s)

echo "== fresh virtual environment ($("$PY" --version))"
"$PY" -m venv "$tmp/venv"
venv_py="$tmp/venv/bin/python"
"$venv_py" -m pip install -q --upgrade pip

echo "== pip install ./python"
t1=$(date +%s)
"$venv_py" -m pip install ./python
t2=$(date +%s)
echo "pip install ./python took $((t2 - t1)) s"

echo "== test requirements"
"$venv_py" -m pip install -q pytest numpy mypy hypothesis
# The [dask] extra's packages, for kane.sweep's tests on a LocalCluster.
"$venv_py" -m pip install -q "dask[distributed]>=2024.1" pandas "pyarrow>=14" tqdm
if [ "${KANE_CI_PINOCCHIO:-0}" = 1 ]; then
    "$venv_py" -m pip install -q pin example-robot-data
else
    echo "live Pinocchio tests skipped (KANE_CI_PINOCCHIO=1 enables them); the committed reference still runs"
fi

echo "== pytest python/tests"
"$venv_py" -m pytest -q python/tests

echo "== stubtest"
# From the temporary directory, so that the installed package is checked;
# mypy.ini and the allowlist are explained in their files.
root="$(pwd)"
(cd "$tmp" && "$venv_py" -m mypy.stubtest kane --mypy-config-file "$root/python/mypy.ini" \
    --allowlist "$root/python/stubtest_allowlist.txt")

echo "python CI took $(($(date +%s) - t0)) s in all"
