#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine: installs what is missing, configures, builds,
# then runs the requested job.
#   ./haystack.sh plan            install, build the `haystack` program (release), and plan the
#                                 needle's trajectory on dataset DS1 with Haystack
#   ./haystack.sh test            install, build (release), run the whole test suite
#   ./haystack.sh build [PRESET]  install and build only (presets: release, debug, asan)
#   ./haystack.sh test asan       the test suite under AddressSanitizer + UBSan
set -euo pipefail
cd "$(dirname "$0")"

# Debian packages the project builds and tests with.
PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config clang-format
  libeigen3-dev libsuitesparse-dev libtinyxml2-dev libassimp-dev liburdfdom-dev
  liblcm-dev liblcm-bin liblcm-java libglib2.0-dev libgtest-dev libgmock-dev
  # the cross-process LCM tests: ip (the loopback multicast route), sysctl (receive buffers)
  iproute2 procps
  libcli11-dev nlohmann-json3-dev libgmsh-dev libpng-dev libnlopt-dev
  # CHOLMOD's BLAS: OpenBLAS (2.5x faster factorisations than the reference BLAS), the threaded
  # build: it is safe to call from parallel scene instances (Debian's serial build is not);
  # SparseLDLSolver sets it to one thread per call.
  libopenblas0-pthread
)

install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "haystack.sh: installing ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    $sudo apt-get update -q
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
  fi
}

build() {
  local preset="$1"
  shift
  # ccache: hit across clones in other folders (CI builds a fresh clone).
  export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j 2 "$@"
}

cmd="${1:-test}"
preset="${2:-release}"
case "$cmd" in
  build)
    install_missing
    build "$preset"
    ;;
  test)
    install_missing
    build "$preset"
    ctest --preset "$preset" -j 2
    ;;
  plan | demo)
    install_missing
    # The program only, not the test suite.
    build "$preset" --target haystack
    # The main job: plan the needle's trajectory on the bundled dataset DS1 with Haystack
    # (static plan, then simulated insertions), headless; the report, pictures, ParaView and
    # 3D Slicer files go to build/plan-DS1/.
    out="build/plan-DS1"
    "build/$preset/tools/haystack" plan scenes/datasets/DS1/DS1.scn --method hst \
      --report "$out/report.json" --png "$out" --vtk "$out/vtk" --markups "$out"
    ;;
  *)
    echo "usage: ./haystack.sh {plan|test|build} [release|debug|asan]" >&2
    exit 2
    ;;
esac
