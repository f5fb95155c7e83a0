#!/usr/bin/env bash
# Set-up for fdem on Debian 12 (bookworm), as root or with sudo:
#   installs the Debian packages the project needs when they are missing (a second run installs
#   nothing), configures and builds, then does what the command asks.
#
#   ./setup.sh          install + build
#   ./setup.sh demo     install + build + run the default scene, plate_hole (prints a summary and
#                       the results path)
#   ./setup.sh test     install + build + run the whole test suite (ctest), then the unit and
#                       verification tests built with the address and undefined-behaviour
#                       sanitizers (build-sanitize/; SANITIZE=0 skips them)
#
# Environment: BUILD_DIR (default build), BUILD_TYPE (Release), JOBS (number of cores).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$here"
action="${1:-build}"
case "$action" in
  build|demo|test) ;;
  -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
  *) echo "setup.sh: unknown action '$action' (use build, demo or test)" >&2; exit 2 ;;
esac

build_dir="${BUILD_DIR:-build}"
build_type="${BUILD_TYPE:-Release}"
jobs="${JOBS:-$(nproc)}"

# --- packages ----------------------------------------------------------------
packages=(
  build-essential cmake ninja-build ccache pkg-config
  libdeal.ii-dev          # deal.II 9.4 with Trilinos, MPI (OpenMPI), HDF5 (OpenMPI), gmsh, p4est
  openmpi-bin             # mpirun: the distributed runs and their tests
  libeigen3-dev
  nlohmann-json3-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev
  gmsh
  python3 python3-numpy python3-matplotlib   # the PNG plots of a run (apps/scripts/plot_run.py)
)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  echo "setup.sh: installing ${#missing[@]} Debian package(s): ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  t0=$(date +%s)
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
  echo "setup.sh: packages installed in $(( $(date +%s) - t0 )) s"
else
  echo "setup.sh: all ${#packages[@]} Debian packages present"
fi

# --- configure and build -----------------------------------------------------
# OpenMPI refuses to run as root without these (deal.II initialises MPI in tests that use it).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
t0=$(date +%s)
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="$build_type"
fi
cmake --build "$build_dir" -j "$jobs"
echo "setup.sh: build done in $(( $(date +%s) - t0 )) s ($build_dir, $build_type)"

case "$action" in
  demo)
    # The default scene: the paper's plate with a hole, in the particle model (1-2 minutes).
    "$build_dir/apps/fdem" run apps/scenes/plate_hole.prm
    ;;
  test)
    (cd "$build_dir" && ctest --output-on-failure -j "$jobs")
    # The sanitizer step: the engine's unit and verification tests (fdem_unit_tests,
    # fdem_input_tests, fdem_verification_tests: the particle engine, the input layer, the
    # coupling's pieces that need no solver) built with AddressSanitizer and
    # UndefinedBehaviorSanitizer (FDEM_SANITIZE) in their own build directory, and run; any
    # report fails the step. SANITIZE=0 skips it.
    if [ "${SANITIZE:-1}" != 0 ]; then
      san_dir="${SANITIZE_BUILD_DIR:-build-sanitize}"
      t0=$(date +%s)
      if [ ! -f "$san_dir/CMakeCache.txt" ]; then
        cmake -S . -B "$san_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DFDEM_SANITIZE=ON
      fi
      cmake --build "$san_dir" -j "$jobs" --target fdem_unit_tests fdem_input_tests \
        fdem_verification_tests
      export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
      export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
      export LSAN_OPTIONS="suppressions=$here/tests/sanitizer_leaks.supp"
      for t in fdem_unit_tests fdem_input_tests fdem_verification_tests; do
        echo "setup.sh: $t under AddressSanitizer + UndefinedBehaviorSanitizer"
        (cd "$san_dir/tests" && "./$t" --gtest_brief=1)
      done
      echo "setup.sh: sanitizer step done in $(( $(date +%s) - t0 )) s ($san_dir)"
    fi
    ;;
esac
