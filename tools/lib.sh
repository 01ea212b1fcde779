# shellcheck shell=bash
# tools/lib.sh: shared set-up for tools/run, tools/test and tools/fuzz (sourced, never executed).
#
# The caller sets `set -euo pipefail` and CTBARIG_LOG_PREFIX (e.g. "tools/run") before
# sourcing. This file provides:
#   CTBARIG_ROOT                     absolute path of the repository root
#   CTBARIG_PACKAGES                 the Debian packages the build and tests need (the ONE list)
#   log MSG... / warn MSG... / die MSG...
#   ensure_packages                  apt-get install whatever in CTBARIG_PACKAGES is missing
#   configure_and_build DIR [ARGS]   configure DIR (only if it has no CMakeCache.txt) with
#                                    the extra cmake ARGS, then `cmake --build DIR -j2`
# The functions return non-zero on failure instead of relying on `set -e`, so they are
# also safe to call as `if configure_and_build ...; then`.

if [[ "${BASH_SOURCE[0]}" == "$0" ]]; then
  echo "tools/lib.sh: this file is sourced by tools/run, tools/test and tools/fuzz, not run" >&2
  exit 2
fi

CTBARIG_ROOT="$(cd "$(dirname "$(readlink -f "${BASH_SOURCE[0]}")")/.." && pwd -P)"
: "${CTBARIG_LOG_PREFIX:=ctbarig}"

# Debian bookworm package names. libbullet-dev ships the double-precision libraries
# (pkg-config bullet-float64), which is the only build ctbarig accepts.
CTBARIG_PACKAGES=(
  cmake
  pkg-config
  gcc
  g++
  make
  libbullet-dev
  libyaml-dev
  libjansson-dev
  liblapacke-dev
  libpng-dev
  libdeflate-dev
  calculix-ccx
  libplplot-dev
  plplot-driver-cairo
  libcairo2-dev
  # Frames (ctbarig run --frames): OpenGL 3.3 core off-screen (llvmpipe), meshes in assets/.
  libosmesa6-dev
  libassimp-dev
  # The frames' text (src/render/font.c) and --video (src/render/video.c, tests/test_render.c).
  libfreetype-dev
  fonts-dejavu-core
  ffmpeg
  # The libFuzzer targets (tools/fuzz, tools/test): clang with its fuzzer and sanitizer runtimes.
  clang
  libclang-rt-14-dev
  # Design studies (ctbarig study): the optimiser (NLopt); Slurm and munge for the real
  # single-node cluster tools/test submits a study to.
  libnlopt-dev
  slurm-wlm
  munge
  # Run and study reports (DIR/report.html, src/report/): libxml2 (the HTML tree, SVG
  # embedding), GLib (base64, UTF-8 repair), libcsv (results.csv); chromium to check the page
  # in a real headless browser (tests/test_report.c), with the page's typeface, DejaVu Sans.
  libxml2-dev
  libglib2.0-dev
  libcsv-dev
  chromium
  fonts-dejavu-core
  # tools/docs: the KPIs of runs in the Markdown files (summary.json); tools/kc --check,
  # tools/reference and tools/study_figures read JSON with python3.
  jq
  python3
  # Add later dependencies here, one per line, and nowhere else.
)

log() { printf '%s: %s\n' "$CTBARIG_LOG_PREFIX" "$*" >&2; }
warn() { printf '%s: warning: %s\n' "$CTBARIG_LOG_PREFIX" "$*" >&2; }
die() {
  printf '%s: error: %s\n' "$CTBARIG_LOG_PREFIX" "$*" >&2
  exit 1
}

# pkg_installed PKG: true when dpkg reports "install ok installed" for PKG.
pkg_installed() {
  local status
  status="$(dpkg-query -W -f='${Status}\n' "$1" 2>/dev/null)" || return 1
  # A multi-arch package prints one line per architecture; any installed one will do.
  [[ "$status" == *"install ok installed"* ]]
}

# ensure_packages: install the missing packages of CTBARIG_PACKAGES; no-op when none are.
ensure_packages() {
  command -v dpkg-query >/dev/null 2>&1 ||
    die "dpkg-query not found: the automatic set-up supports Debian (bookworm) only; install these by hand: ${CTBARIG_PACKAGES[*]}"

  local pkg missing=()
  for pkg in "${CTBARIG_PACKAGES[@]}"; do
    pkg_installed "$pkg" || missing+=("$pkg")
  done
  if ((${#missing[@]} == 0)); then
    log "all ${#CTBARIG_PACKAGES[@]} required Debian packages are installed"
    return 0
  fi

  log "missing Debian packages: ${missing[*]}"
  command -v apt-get >/dev/null 2>&1 ||
    die "apt-get not found, cannot install: ${missing[*]}"
  local sudo=()
  if [[ "$(id -u)" != 0 ]]; then
    command -v sudo >/dev/null 2>&1 ||
      die "not root and sudo is not available; as root run: apt-get install ${missing[*]}"
    sudo=(sudo)
  fi
  # `env` (not sudo's VAR=value syntax) so the variable survives sudo's env_reset.
  local apt=("${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get)
  log "running: ${apt[*]} update"
  "${apt[@]}" update || die "apt-get update failed"
  log "running: ${apt[*]} install -y --no-install-recommends ${missing[*]}"
  "${apt[@]}" install -y --no-install-recommends "${missing[@]}" ||
    die "apt-get install failed for: ${missing[*]}"

  for pkg in "${missing[@]}"; do
    pkg_installed "$pkg" || die "package $pkg is still not installed after apt-get install"
  done
  log "installed: ${missing[*]}"
}

# configure_and_build DIR [CMAKE_ARGS...]: DIR is relative to the repository root or absolute.
# Configures only when DIR has no CMakeCache.txt (or no generated build system, which is what
# an interrupted or failed first configure leaves), so the CMAKE_ARGS apply to the first
# configure only; delete DIR to change them. The build itself is a no-op when DIR is current.
configure_and_build() {
  local dir="${1:?configure_and_build: missing build directory}"
  shift
  [[ "$dir" == /* ]] || dir="$CTBARIG_ROOT/$dir"

  if [[ ! -f "$dir/CMakeCache.txt" ]] ||
    [[ ! -f "$dir/Makefile" && ! -f "$dir/build.ninja" ]]; then
    log "configuring $dir${*:+ ($*)}"
    cmake -S "$CTBARIG_ROOT" -B "$dir" "$@" || {
      warn "cmake configure failed in $dir"
      return 1
    }
  fi
  log "building $dir"
  cmake --build "$dir" -j2 || {
    warn "build failed in $dir"
    return 1
  }
}
