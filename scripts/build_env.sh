# Sourced by scripts/test.sh and scripts/demo.sh: every compiler call of the build, and of
# the builds the tests make of their own (the sanitizer tree, the fuzz targets, the wheel
# through pip), goes through ccache (Debian's), its cache beside the Simbody build in
# ${THORLX_CACHE_DIR:-~/.cache/thorlx}/ccache. On a machine that built once, a fresh
# clone compiles from the cache. Paths below the checkout are hashed relative to it
# (CCACHE_BASEDIR), so a clone elsewhere hits too. THORLX_CCACHE=off leaves it out.
if [ "${THORLX_CCACHE:-on}" != off ] && command -v ccache >/dev/null; then
  export CCACHE_DIR="${CCACHE_DIR:-${THORLX_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/thorlx}/ccache}"
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(pwd -P)}"
  export CCACHE_NOHASHDIR=true
  export CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-5G}"
  # CMake takes these as the default launchers of every tree it configures anew.
  export CMAKE_C_COMPILER_LAUNCHER=ccache CMAKE_CXX_COMPILER_LAUNCHER=ccache
fi
