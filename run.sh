#!/usr/bin/env bash
# cobuild's one entry point: installs what the build needs, builds, and runs.
#   bash run.sh mission [cobuild run flags...]  the paper's construction mission, video + summary
#   bash run.sh test                            the whole test suite (release build)
#   bash run.sh test-asan                       the whole test suite under ASan+UBSan
#   bash run.sh fuzz [seconds]                  the fuzz targets, SECONDS (default 20) each (clang)
#   bash run.sh setup                           only install the Debian packages
#   bash run.sh build [preset]                  only build (default preset: release)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$here"

# Debian 12 packages; nothing else is fetched.
packages=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev libbox2d-dev libopencv-dev libtomlplusplus-dev libpng-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
  ffmpeg python3 python3-matplotlib
  clang libclang-rt-14-dev llvm-14
  slurmctld slurmd slurm-client munge
)

setup() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "run.sh: installing ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

jobs="$(nproc 2>/dev/null || echo 2)"

build() {
  local preset="$1"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
}

# CI turns warnings into errors; a user's build keeps them as warnings.
release_preset() { if [ "${CI:-}" = "true" ]; then echo ci; else echo release; fi; }
asan_preset() { if [ "${CI:-}" = "true" ]; then echo ci-asan; else echo asan; fi; }

cmd="${1:-}"
[ $# -gt 0 ] && shift
case "$cmd" in
  setup) setup ;;
  build) setup; build "${1:-release}" ;;
  mission)
    setup
    preset="$(release_preset)"
    build "$preset" >/dev/null
    mkdir -p out
    "build/$preset/src/cobuild" run scenes/construction.toml --backend box2d \
      --video out/construction.mp4 "$@"
    ;;
  test)
    setup
    preset="$(release_preset)"
    build "$preset"
    ctest --preset "$preset" -j "$jobs" --timeout 600
    ;;
  test-asan)
    setup
    preset="$(asan_preset)"
    build "$preset"
    ctest --preset "$preset" -j "$jobs" --timeout 900
    ;;
  fuzz)
    # libFuzzer with ASan+UBSan in its own build (build/fuzz): the gcc builds stay as they are.
    setup
    build fuzz
    bash tests/fuzz/run_fuzz.sh build/fuzz/tests/fuzz "${1:-20}"
    ;;
  *)
    sed -n '2,9p' "$0" >&2
    exit 2
    ;;
esac
