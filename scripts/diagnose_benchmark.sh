#!/usr/bin/env bash
# Benchmark, not CI: the full hidden-effect matrix (every catalogue effect and every
# generic family hidden in synthetic data, each diagnosed from scratch; ctest label
# long), then the confusion matrices of its rows (scripts/confusion_matrix.py ->
# docs/diagnose_confusion.md) and each case's wall time. CI runs three cases of each
# matrix (label diagnosis). Takes tens of minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
. scripts/build_env.sh
cmake --preset release -DTHORLX_SIMBODY="${THORLX_SIMBODY:-release}" -DTHORLX_BUILD_TESTS=ON > /dev/null
cmake --build --preset release -j"$(nproc)" --target test_diagnose_hidden_effect_matrix_all test_diagnose_families_all
ctest --preset release -j"$(nproc)" -L long "$@"
echo "wall time per case (s):"
for f in build/release/artifacts/confusion/*.json; do
  python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); print("  %-40s %7.1f" % (sys.argv[1].split("/")[-1][:-5], r.get("wall_s", float("nan"))))' "$f"
done
python3 scripts/confusion_matrix.py build/release/artifacts/confusion > build/release/artifacts/diagnose_confusion.md
echo "confusion matrices: build/release/artifacts/diagnose_confusion.md"
