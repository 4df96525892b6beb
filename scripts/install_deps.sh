#!/usr/bin/env bash
# Installs the Debian packages libthorlx builds against, only those missing, then the
# Release build of Simbody (scripts/build_simbody_release.sh: Debian's own source built
# once per machine into a cache; skipped with THORLX_SIMBODY=debian).
# Non-interactive; safe to run repeatedly. Needs root (or sudo) when something is missing.
set -euo pipefail
PACKAGES=(
  cmake ninja-build g++ pkg-config
  ccache                # compiler cache: a fresh clone, the sanitizer tree and the wheel reuse objects (scripts/build_env.sh)
  libsimbody-dev        # multibody dynamics (3.7)
  libceres-dev          # calibration (2.1)
  liblcm-dev liblcm-bin liblcm-java libglib2.0-dev   # streaming; glib for lcm.pc
  default-jre-headless  # Java for the LCM TCP hub of liblcm-java (lcm.lcm.TCPService) the stream tests start
  liburdfdom-dev libtinyxml-dev                      # model files (urdfdom reads URDF, tinyxml our extension)
  libeigen3-dev libgtest-dev
  nlohmann-json3-dev   # scenario files and summaries
  python3
  python3-venv         # the FMU test (ctest fmu_fmpy) installs FMPy from PyPI into a venv of the build tree
  dpkg-dev             # apt-get source: Simbody's Debian source package for the Release build
  python3-plotly       # plotly.js, inlined into the HTML comparison report (/usr/share/python3-plotly/plotly.js)
  esbuild              # minifies that plotly.js at build time (8.7 MB -> 3.8 MB; the report gzips it further)
  zlib1g-dev           # gzip for the report's inlined plotly.js
  pybind11-dev         # the Python package's binding (python/, ctest python_package)
  chromium             # headless browser that tests the HTML comparison report
  clang libclang-rt-14-dev   # libFuzzer, AddressSanitizer and UBSan runtimes: ctest embed_sanitizers, fuzz_smoke
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
else
  echo "install_deps: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
case "${THORLX_SIMBODY:-release}" in
  release) bash "$(dirname "$0")/build_simbody_release.sh" >/dev/null ;;
  debian) echo "install_deps: THORLX_SIMBODY=debian: Debian's binary Simbody (no Release build)" ;;
  *) echo "install_deps: THORLX_SIMBODY must be 'release' or 'debian', got '$THORLX_SIMBODY'" >&2; exit 2 ;;
esac
