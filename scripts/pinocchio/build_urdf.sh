#!/usr/bin/env bash
# Build the Pinocchio timing of the vendored URDF robots (urdf_robots_timing.cpp)
# and write the model dumps it reads.  Needs: pip install pin cmeel-eigen numpy
# Usage: bash scripts/pinocchio/build_urdf.sh [native]   (OUT=dir, default /tmp)
#   default: linked build only (~1 min); "native": also the header-only
#   -O3 -march=native build (several minutes on 2 cores).
set -euo pipefail
cd "$(dirname "$0")"
PREFIX=$(python3 -c "import cmeel, os; print(os.path.join(os.path.dirname(cmeel.__path__[0]), 'cmeel.prefix'))")
OUT=${OUT:-/tmp}
DEFS="-DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12"
INC="-I$PREFIX/include -I$PREFIX/include/eigen3"
set -x
python3 urdf_dump.py "$OUT"
# 1) linked: aba/crba from the wheel's libpinocchio_default.so (baseline x86-64;
#    no -march=native, which would change Eigen's alignment and the Model layout).
g++ -O3 -DNDEBUG -std=c++17 $DEFS -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION $INC \
    urdf_robots_timing.cpp -o "$OUT/pin_urdf_linked" \
    -L"$PREFIX/lib" -lpinocchio_default -Wl,-rpath,"$PREFIX/lib"
if [ "${1:-}" = native ]; then
  # 2) header-only: every algorithm compiled here with -O3 -march=native.
  g++ -O3 -march=native -DNDEBUG -std=c++17 $DEFS $INC \
      urdf_robots_timing.cpp -o "$OUT/pin_urdf_header_native"
fi
