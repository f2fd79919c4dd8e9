#!/usr/bin/env bash
# Build the two Pinocchio timing binaries of chains_aba.cpp (the issue-11
# scaling models), the same two ways as build.sh builds the space robot's.
# Needs: pip install pin cmeel-eigen
set -euo pipefail
cd "$(dirname "$0")"
PREFIX=$(python3 -c "import cmeel, os; print(os.path.join(os.path.dirname(cmeel.__path__[0]), 'cmeel.prefix'))")
OUT=${OUT:-/tmp}
DEFS="-DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12"
INC="-I$PREFIX/include -I$PREFIX/include/eigen3"
set -x
# 1) linked: aba/crba from the wheel's library (baseline x86-64, see build.sh).
g++ -O3 -DNDEBUG -std=c++17 $DEFS -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION $INC \
    chains_aba.cpp -o "$OUT/pin_chains_linked" \
    -L"$PREFIX/lib" -lpinocchio_default -Wl,-rpath,"$PREFIX/lib"
# 2) header-only, -march=native: Pinocchio's best case on this machine.
g++ -O3 -march=native -DNDEBUG -std=c++17 $DEFS $INC \
    chains_aba.cpp -o "$OUT/pin_chains_header_native"
