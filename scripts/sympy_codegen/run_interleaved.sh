#!/usr/bin/env bash
# Interleaved timing: the SymPy-generated du/dt (bench_sympy.c) against Pinocchio's native
# forward dynamics of the same space robot (scripts/pinocchio/space_robot_aba.cpp), and
# optionally a third program, in alternating rounds on the same (shared, noisy) machine.
#
# Usage: bash scripts/sympy_codegen/run_interleaved.sh [ROUNDS]      (default 3, at least 1)
#
# Environment (all optional):
#   OUT           build directory (default /tmp/sympy_codegen_bench)
#   PYTHON        interpreter with the pin wheel, for Pinocchio's headers and library
#                 (default python3); EIGEN_PREFIX: a cmeel.prefix with cmeel-eigen
#                 (default: pin's own).  Both are passed to scripts/pinocchio/build.sh, which
#                 builds $OUT/pin_linked and $OUT/pin_header_native if they are missing.
#   PIN_BUILDS    which Pinocchio builds to run: "linked native" (default), "linked", "native"
#   SYMPY_CALLS, SYMPY_REPS   bench_sympy arguments (default 1000000 11)
#   SYMPY_CFLAGS  gcc flags for bench_sympy and the generated C (default -O2, the reference's)
#   PIN_CALLS, PIN_REPS       space_robot_aba arguments (default 200000 7)
#   EXTRA_CMD     the hook for a third program: a shell command run in every round, in the
#                 repository root, after the others.  Its output must contain a line
#                 "RESULT <label> median_ns <ns per call>" (the format bench_sympy prints);
#                 the label is used in the table.  Example (our criterion bench):
#                   EXTRA_CMD='cargo bench -q --bench dynamics -- space_robot/udot --warm-up-time 2 \
#                     --measurement-time 5 >/dev/null && python3 -c "import json; \
#                     e = json.load(open(\"target/criterion/space_robot_udot/new/estimates.json\")); \
#                     print(\"RESULT kane median_ns\", e[\"median\"][\"point_estimate\"])"'
#
# Per round it prints the load average, each program's median ns per call and the ratios
# SymPy / Pinocchio (and EXTRA / Pinocchio, EXTRA / SymPy).  The programs' order is reversed
# every other round, so that a load trend does not favour one of them.  Only ratios from the
# same round mean anything on a shared machine.
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
ROUNDS=${1:-3}
OUT=${OUT:-/tmp/sympy_codegen_bench}
PIN_BUILDS=${PIN_BUILDS:-linked native}
SYMPY_CALLS=${SYMPY_CALLS:-1000000}
SYMPY_REPS=${SYMPY_REPS:-11}
SYMPY_CFLAGS=${SYMPY_CFLAGS:--O2}
PIN_CALLS=${PIN_CALLS:-200000}
PIN_REPS=${PIN_REPS:-7}
EXTRA_CMD=${EXTRA_CMD:-}
if ! [[ "$ROUNDS" =~ ^[1-9][0-9]*$ ]]; then
  echo "ROUNDS must be a positive integer, got '$ROUNDS'" >&2
  exit 2
fi
for b in $PIN_BUILDS; do
  case $b in linked|native) ;; *) echo "PIN_BUILDS: unknown build '$b' (linked, native)" >&2; exit 2;; esac
done
mkdir -p "$OUT"

# ---- builds ----------------------------------------------------------------------------
# shellcheck disable=SC2086  # SYMPY_CFLAGS is a list of flags
gcc $SYMPY_CFLAGS -std=c99 -Wall -Wextra -Werror "$HERE/bench_sympy.c" "$HERE/space_robot_sympy.c" \
  -o "$OUT/bench_sympy" -lm
need_pin=0
for b in $PIN_BUILDS; do
  bin=$OUT/pin_linked; [ "$b" = native ] && bin=$OUT/pin_header_native
  [ -x "$bin" ] || need_pin=1
done
if [ $need_pin = 1 ]; then
  echo "building Pinocchio timing binaries in $OUT (scripts/pinocchio/build.sh; header-only takes minutes)"
  OUT="$OUT" bash "$ROOT/scripts/pinocchio/build.sh" > "$OUT/pin_build.log" 2>&1 ||
    { echo "Pinocchio build failed, see $OUT/pin_build.log" >&2; exit 1; }
fi

# ---- runners: each prints one number, the median ns per call -------------------------
run_sympy() {
  "$OUT/bench_sympy" "$SYMPY_CALLS" "$SYMPY_REPS" | tee -a "$OUT/raw.txt" |
    awk '$1 == "RESULT" && $3 == "median_ns" { print $4 }'
}
# space_robot_aba prints e.g. "(a)  aba LOCAL (8-DOF ...)   min  x ns   median  y ns   [...]".
# (a) is Pinocchio's full forward dynamics (aba on the 8-DOF model); (b) is crba + rnea +
# LLT of the 6x6 base block.  Both are printed; the ratio uses (a).
run_pin() {
  local bin=$1
  "$bin" "$PIN_CALLS" "$PIN_REPS" | tee -a "$OUT/raw.txt" | awk '
    /^\(a\)  aba LOCAL/ { for (i = 1; i <= NF; i++) if ($i == "median") a = $(i + 1) }
    /^\(b\)  crba LOCAL/ { for (i = 1; i <= NF; i++) if ($i == "median") b = $(i + 1) }
    END { if (a == "" || b == "") exit 1; print a, b }'
}
run_extra() {
  (cd "$ROOT" && bash -c "$EXTRA_CMD") | tee -a "$OUT/raw.txt" |
    awk '$1 == "RESULT" && $3 == "median_ns" { l = $2; v = $4 } END { if (v == "") exit 1; print l, v }'
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", a / b }'; }
need() { [[ "$1" =~ ^[0-9.]+$ ]] || { echo "round $r: no figure from $2 (got '$1'), see $OUT/raw.txt" >&2; exit 1; }; }

programs="sympy"
for b in $PIN_BUILDS; do programs="$programs pin_$b"; done
[ -n "$EXTRA_CMD" ] && programs="$programs extra"

echo "# run_interleaved.sh: $ROUNDS rounds, $(date -u '+%Y-%m-%d %H:%M:%S UTC'), nproc $(nproc)"
echo "# $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'); gcc $(gcc -dumpfullversion)"
echo "# sympy: bench_sympy $SYMPY_CALLS calls x $SYMPY_REPS reps (gcc $SYMPY_CFLAGS); pinocchio: $PIN_CALLS calls x $PIN_REPS reps"
echo "# pin_linked: -O3, libpinocchio_default (SSE2); pin_native: header-only -O3 -march=native"
echo "# (a) = aba on the full 8-DOF model, (b) = crba + rnea + 6x6 LLT; all figures are medians, ns per call"
: > "$OUT/raw.txt"
declare -A val
for ((r = 1; r <= ROUNDS; r++)); do
  order=$programs
  if (( r % 2 == 0 )); then order=$(echo $programs | tr ' ' '\n' | tac | tr '\n' ' '); fi
  load_before=$(cut -d' ' -f1-3 /proc/loadavg)
  for p in $order; do
    case $p in
      sympy) val[$r,sympy]=$(run_sympy) ;;
      pin_linked) read -r a b < <(run_pin "$OUT/pin_linked"); val[$r,pin_linked]=$a; val[$r,pin_linked_b]=$b ;;
      pin_native) read -r a b < <(run_pin "$OUT/pin_header_native"); val[$r,pin_native]=$a; val[$r,pin_native_b]=$b ;;
      extra) read -r l v < <(run_extra); val[$r,extra]=$v; extra_label=$l ;;
    esac
  done
  need "${val[$r,sympy]:-}" bench_sympy
  for b in $PIN_BUILDS; do need "${val[$r,pin_$b]:-}" "pin_$b"; need "${val[$r,pin_${b}_b]:-}" "pin_$b"; done
  [ -z "$EXTRA_CMD" ] || need "${val[$r,extra]:-}" EXTRA_CMD
  load_after=$(cut -d' ' -f1-3 /proc/loadavg)
  line="round $r [order: $(echo $order)] load $load_before -> $load_after: sympy ${val[$r,sympy]}"
  for b in $PIN_BUILDS; do
    line="$line | pin_$b (a) ${val[$r,pin_$b]} (b) ${val[$r,pin_${b}_b]}, sympy/pin_$b(a) $(ratio "${val[$r,sympy]}" "${val[$r,pin_$b]}")"
  done
  if [ -n "$EXTRA_CMD" ]; then
    line="$line | $extra_label ${val[$r,extra]}, $extra_label/sympy $(ratio "${val[$r,extra]}" "${val[$r,sympy]}")"
    for b in $PIN_BUILDS; do
      line="$line, $extra_label/pin_$b(a) $(ratio "${val[$r,extra]}" "${val[$r,pin_$b]}")"
    done
  fi
  echo "$line"
done

# ---- summary: medians over the rounds -------------------------------------------------
median() { tr ' ' '\n' | sed '/^$/d' | sort -g | awk '{ a[NR] = $1 } END { if (NR % 2) print a[(NR + 1) / 2]; else printf "%.3f\n", (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }
col() { local k=$1 s=""; for ((r = 1; r <= ROUNDS; r++)); do s="$s ${val[$r,$k]}"; done; echo "$s"; }
rcol() { local a=$1 b=$2 s=""; for ((r = 1; r <= ROUNDS; r++)); do s="$s $(ratio "${val[$r,$a]}" "${val[$r,$b]}")"; done; echo "$s"; }
echo "summary over $ROUNDS rounds (median of the per-round figures):"
echo "  sympy ns per call: $(col sympy | median)   [$(col sympy | sed 's/^ //')]"
for b in $PIN_BUILDS; do
  echo "  pin_$b (a) aba ns per call: $(col pin_$b | median)   [$(col pin_$b | sed 's/^ //')]"
  echo "  pin_$b (b) crba+rnea+LLT ns per call: $(col pin_${b}_b | median)   [$(col pin_${b}_b | sed 's/^ //')]"
  echo "  ratio sympy / pin_$b (a): $(rcol sympy pin_$b | median)   [$(rcol sympy pin_$b | sed 's/^ //')]"
done
if [ -n "$EXTRA_CMD" ]; then
  echo "  $extra_label ns per call: $(col extra | median)   [$(col extra | sed 's/^ //')]"
  echo "  ratio $extra_label / sympy: $(rcol extra sympy | median)   [$(rcol extra sympy | sed 's/^ //')]"
  for b in $PIN_BUILDS; do
    echo "  ratio $extra_label / pin_$b (a): $(rcol extra pin_$b | median)   [$(rcol extra pin_$b | sed 's/^ //')]"
  done
fi
echo "# raw output of every program: $OUT/raw.txt"
