#!/usr/bin/env bash
# Builds Simbody Release (NDEBUG: Simbody's internal assertions off) from Debian's own
# source package, the same version and patches as the binary libsimbody-dev, into a
# per-machine cache outside the repository and every build tree:
#
#   ${THORLX_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/thorlx}/simbody-<debian version>-<key>/
#
# <key> is a hash of what the binaries depend on (the CMake flags below and the
# compiler's version): the build runs once per machine and again only when the source
# version or a flag changes. A finished build is moved into place whole, so an
# interrupted one is never taken for a cache hit. The stable link simbody-release in
# the cache folder points at the current build; CMake finds it there
# (cmake/ThorlxDependencies.cmake, THORLX_SIMBODY=release).
#
# Prints the install prefix on its last line. About 8-10 minutes on 2 cores the first
# time (reference.md section 8), instant afterwards. Needs root (or sudo) the first time,
# to enable deb-src and install Simbody's build dependencies.
set -euo pipefail

cache=${THORLX_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/thorlx}
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive

# The version Debian would install: the binary package's candidate (the source matches it).
version=$(apt-cache policy libsimbody-dev 2>/dev/null | awk '/Candidate:/ {print $2}')
if [ -z "$version" ] || [ "$version" = "(none)" ]; then
  echo "build_simbody_release: apt knows no libsimbody-dev (is this Debian 12 with 'main' enabled?)" >&2
  exit 1
fi

CMAKE_FLAGS=(
  -DCMAKE_BUILD_TYPE=Release
  -DBUILD_TESTING=OFF -DBUILD_EXAMPLES=OFF -DBUILD_VISUALIZER=OFF
  -DBUILD_STATIC_LIBRARIES=OFF
  -DCMAKE_INSTALL_LIBDIR=lib
  '-DCMAKE_INSTALL_RPATH=$ORIGIN'   # the three libraries find each other wherever the cache is
)
compiler=$(c++ --version | head -1)
key=$(printf '%s\n' "$version" "$compiler" "${CMAKE_FLAGS[@]}" | sha256sum | cut -c1-12)
prefix="$cache/simbody-${version//[:~+]/_}-$key"

if [ -f "$prefix/BUILD_INFO" ]; then
  ln -sfn "$(basename "$prefix")" "$cache/simbody-release"
  echo "build_simbody_release: cached ($prefix)" >&2
  echo "$prefix"
  exit 0
fi

echo "build_simbody_release: building Simbody $version Release into $prefix (once per machine, ~10 min on 2 cores)" >&2

# deb-src for the Debian suites already configured: Debian 12 keeps them in deb822 files.
if ! apt-get source --print-uris simbody >/dev/null 2>&1; then
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    grep -q "deb.debian.org\|debian" "$f" || continue
    $SUDO sed -i -E 's/^Types: deb$/Types: deb deb-src/' "$f"
  done
  if [ -f /etc/apt/sources.list ] && grep -qE '^deb .*debian' /etc/apt/sources.list; then
    grep -E '^deb .*debian' /etc/apt/sources.list | sed 's/^deb /deb-src /' |
      $SUDO tee /etc/apt/sources.list.d/thorlx-deb-src.list >/dev/null
  fi
  $SUDO apt-get update -q >&2
fi
# Simbody's build dependencies (Debian's build-dep list; the visualizer's are not needed).
missing=()
for p in cmake g++ liblapack-dev libblas-dev dpkg-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}" >&2
fi

mkdir -p "$cache"
work=$(mktemp -d "$cache/.simbody-build.XXXXXX")
trap 'rm -rf "$work"' EXIT
(
  cd "$work"
  apt-get source -q "simbody=$version" >&2
  src=$(find . -maxdepth 1 -type d -name 'simbody-*' | head -1)
  [ -n "$src" ] || { echo "build_simbody_release: apt-get source unpacked nothing" >&2; exit 1; }
  # 3.7's package-config step needs the visualizer's install folder even without the visualizer.
  cmake -S "$src" -B build -G Ninja "${CMAKE_FLAGS[@]}" \
        -DCMAKE_INSTALL_PREFIX="$prefix" -DSIMBODY_VISUALIZER_INSTALL_DIR="$prefix/libexec" >&2
  cmake --build build -j"$(nproc)" >&2
  # Install into a staging folder first; the prefix appears only when complete.
  DESTDIR="$work/stage" cmake --install build >&2
)
mkdir -p "$(dirname "$prefix")"
rm -rf "$prefix"
mv "$work/stage$prefix" "$prefix"
{
  echo "simbody $version (Debian source package, Debian's patches)"
  echo "compiler $compiler"
  printf 'flag %s\n' "${CMAKE_FLAGS[@]}"
  echo "built $(date -u +%Y-%m-%dT%H:%M:%SZ)"
} > "$prefix/BUILD_INFO"
ln -sfn "$(basename "$prefix")" "$cache/simbody-release"
# Builds for another version or other flags are not used again.
find "$cache" -maxdepth 1 -type d -name 'simbody-*' ! -path "$prefix" -exec rm -rf {} +
echo "build_simbody_release: done ($prefix)" >&2
echo "$prefix"
