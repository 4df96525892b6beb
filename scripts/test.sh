#!/usr/bin/env bash
# Installs missing Debian packages, builds the release preset and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake --preset release -DTHORLX_SIMBODY="${THORLX_SIMBODY:-release}" -DTHORLX_BUILD_TESTS=ON
cmake --build --preset release -j"$(nproc)"
ctest --preset release -j"$(nproc)"
