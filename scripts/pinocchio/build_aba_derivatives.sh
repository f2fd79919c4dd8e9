#!/usr/bin/env bash
# Build the Pinocchio computeABADerivatives timing (aba_derivatives_timing.cpp)
# and write the URDF model dumps it reads (urdf_dump.py).
# Needs: pip install pin cmeel-eigen numpy
# Usage: PYTHON=/path/to/python bash scripts/pinocchio/build_aba_derivatives.sh   (OUT=dir, default /tmp)
# Writes $OUT/pin_aba_derivatives_linked (-O3, baseline x86-64, linked to the
# wheel's libpinocchio_default: the build flags of the other linked timings)
# and $OUT/pin_aba_derivatives_header_native (-O3 -march=native, header-only).
set -euo pipefail
cd "$(dirname "$0")"
PYTHON=${PYTHON:-python3}
PREFIX=$("$PYTHON" -c "import cmeel, os; print(os.path.join(os.path.dirname(cmeel.__path__[0]), 'cmeel.prefix'))")
OUT=${OUT:-/tmp}
DEFS="-DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12"
# The pin wheel ships no Eigen headers: EIGEN_PREFIX is the cmeel.prefix of an
# environment with cmeel-eigen installed (default: the same as PREFIX).
EIGEN_PREFIX=${EIGEN_PREFIX:-$PREFIX}
INC="-I$PREFIX/include -I$EIGEN_PREFIX/include/eigen3"
set -x
"$PYTHON" urdf_dump.py "$OUT"
g++ -O3 -DNDEBUG -std=c++17 $DEFS -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION $INC \
    aba_derivatives_timing.cpp -o "$OUT/pin_aba_derivatives_linked" \
    -L"$PREFIX/lib" -lpinocchio_default -Wl,-rpath,"$PREFIX/lib"
g++ -O3 -march=native -DNDEBUG -std=c++17 $DEFS $INC \
    aba_derivatives_timing.cpp -o "$OUT/pin_aba_derivatives_header_native"
