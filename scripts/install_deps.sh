#!/usr/bin/env bash
# Installs the Debian packages libthorlx builds against, only those missing.
# Non-interactive; safe to run repeatedly. Needs root (or sudo) when something is missing.
set -euo pipefail
PACKAGES=(
  cmake ninja-build g++ pkg-config
  libsimbody-dev        # multibody dynamics (3.7)
  libceres-dev          # calibration (2.1)
  liblcm-dev liblcm-bin liblcm-java libglib2.0-dev   # streaming; glib for lcm.pc
  default-jre-headless  # Java for the LCM TCP hub of liblcm-java (lcm.lcm.TCPService) the stream tests start
  liburdfdom-dev libtinyxml-dev                      # model files (urdfdom reads URDF, tinyxml our extension)
  libeigen3-dev libgtest-dev
  nlohmann-json3-dev   # scenario files and summaries
  python3
  python3-venv         # the FMU test (ctest fmu_fmpy) installs FMPy from PyPI into a venv of the build tree
  python3-plotly       # plotly.js, inlined into the HTML comparison report (/usr/share/python3-plotly/plotly.js)
  chromium             # headless browser that tests the HTML comparison report
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
