#!/usr/bin/env bash
# Installs missing Debian packages, builds the release preset and runs the test suite:
# every test but the full hidden-effect matrix (label long; scripts/diagnose_benchmark.sh
# runs it). Extra arguments go to ctest, e.g. -LE 'long|diagnosis|build' for the
# fast tests alone (docs/testing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
. scripts/build_env.sh
cmake --preset release -DTHORLX_SIMBODY="${THORLX_SIMBODY:-release}" -DTHORLX_BUILD_TESTS=ON
cmake --build --preset release -j"$(nproc)"
ctest --preset release -j"$(nproc)" -LE long "$@"
