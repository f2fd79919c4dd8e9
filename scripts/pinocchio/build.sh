#!/usr/bin/env bash
# Build the two Pinocchio timing binaries of space_robot_aba.cpp.
# Needs: pip install pin cmeel-eigen   (cmeel-eigen: the pin wheel ships no Eigen headers)
set -euo pipefail
cd "$(dirname "$0")"
# PYTHON: the interpreter with the pin wheel (default python3).  EIGEN_PREFIX: the
# cmeel.prefix of an environment with cmeel-eigen (default: the same as pin's).
PYTHON=${PYTHON:-python3}
PREFIX=$("$PYTHON" -c "import cmeel, os; print(os.path.join(os.path.dirname(cmeel.__path__[0]), 'cmeel.prefix'))")
EIGEN_PREFIX=${EIGEN_PREFIX:-$PREFIX}
OUT=${OUT:-/tmp}
DEFS="-DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12"
INC="-I$PREFIX/include -I$EIGEN_PREFIX/include/eigen3"
set -x
# 1) linked: aba/crba from the wheel's libpinocchio_default.so.  No -march=native here: the
#    wheel is built for baseline x86-64 (16-byte Eigen alignment); AVX/AVX-512 would change
#    Eigen's alignment and hence the layout of Model/Data shared with the library.
g++ -O3 -DNDEBUG -std=c++17 $DEFS -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION $INC \
    space_robot_aba.cpp -o "$OUT/pin_linked" \
    -L"$PREFIX/lib" -lpinocchio_default -Wl,-rpath,"$PREFIX/lib"
# 2) header-only: every algorithm compiled here with -O3 -march=native (takes ~2-3 min).
g++ -O3 -march=native -DNDEBUG -std=c++17 $DEFS $INC \
    space_robot_aba.cpp -o "$OUT/pin_header_native"
