# Shared by deploy/demo and deploy/test: install what is missing, then configure and build.
# Sourced, not run. Honours BUILD_DIR (default: <repo>/build) and BUILD_TYPE (default: Release).
set -euo pipefail

RIVERMAP_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$RIVERMAP_ROOT/build}"
BUILD_TYPE="${BUILD_TYPE:-Release}"
JOBS="${JOBS:-2}"

log() { printf '[rivermap] %s\n' "$*" >&2; }

# Installs the packages of deploy/packages.txt that are not installed yet. apt-get update runs only when
# something is missing, so a machine that has everything never touches the network.
ensure_packages() {
  local wanted missing=()
  wanted=$(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$RIVERMAP_ROOT/deploy/packages.txt")
  for pkg in $wanted; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$pkg")
    fi
  done
  # NodeSource's nodejs brings npm; Debian's nodejs has it as its own package.
  command -v npm >/dev/null || missing+=(npm)
  [ ${#missing[@]} -eq 0 ] && return 0
  log "installing missing packages: ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { log "not root and no sudo: install ${missing[*]} by hand"; exit 1; }
    sudo="sudo"
  fi
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -q
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# Configures once, then builds incrementally.
build_rivermap() {
  if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
    log "configuring $BUILD_DIR ($BUILD_TYPE)"
    cmake -S "$RIVERMAP_ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE="$BUILD_TYPE"
  fi
  log "building with -j$JOBS"
  cmake --build "$BUILD_DIR" -j"$JOBS"
}

# The fuzz tree (build-fuzz): clang with ASan + UBSan and libFuzzer; only the harnesses and what they link are
# built (docs/fuzzing.md). Configured once, then built incrementally.
FUZZ_BUILD_DIR="${FUZZ_BUILD_DIR:-$RIVERMAP_ROOT/build-fuzz}"
build_fuzzers() {
  if [ ! -f "$FUZZ_BUILD_DIR/CMakeCache.txt" ]; then
    log "configuring $FUZZ_BUILD_DIR (clang, ASan + UBSan, libFuzzer)"
    cmake -S "$RIVERMAP_ROOT" -B "$FUZZ_BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRIVERMAP_FUZZ=ON \
      -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++
  fi
  log "building the fuzz harnesses with -j$JOBS"
  cmake --build "$FUZZ_BUILD_DIR" -j"$JOBS" --target rivermap_fuzzers
}
