#!/usr/bin/env bash
# Installs the Debian packages fesctl needs to build, test and run. Does nothing when
# they are all present. Needs root (or sudo) only when something is missing.
# --bench adds the optional packages of scripts/bench-compare.sh (not needed by CI).
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config  # toolchain
  clang libclang-rt-14-dev                            # libFuzzer harnesses (CI fuzz step)
  clang-format clang-tidy                             # style and static checks in CI (.clang-format, .clang-tidy)
  libeigen3-dev                                       # linear algebra
  libboost-dev                                        # boost::container::small_vector: polynomial coefficients kept off the heap
  libgtest-dev libgmock-dev                           # unit tests
  libbenchmark-dev                                    # bench/
  libcli11-dev                                        # command line
  libtomlplusplus-dev                                 # session / design spec files
  nlohmann-json3-dev                                  # --json answers, summary.json, JSON echo of declared options
  libfmt-dev                                          # formatting
  libmatio-dev                                        # MATLAB .mat datasets and logs
  zlib1g-dev                                          # MAT size check inflates compressed variables (src/ident/mat_file_check.cpp)
  gnuplot-nox                                         # report plots
  python3                                             # the independent ScienceMode2 client test (standard library only)
  python3-dev python3-pybind11 pybind11-dev          # the fesctl Python package (python/): bindings for Debian's python3
  python3-numpy                                       # arrays in and out of the Python package
  python3-pytest                                      # python/tests (CTest runs them)
  python3-matplotlib                                  # examples/python/m1_lqg.py plots S, T, W (run headless in CI)
  libcpp-httplib-dev                                  # the live view's web server (fesctl session ... --live)
  chromium nodejs                                     # the live view's headless browser test (puppeteer-core from npm)
  valgrind                                            # cli.serialised_threads: a simulated session with its threads run one at a time
)
if [ "${1:-}" = "--bench" ]; then
  packages+=(octave octave-control)  # scripts/bench-compare.sh: the same tasks in GNU Octave (optional)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# npm: Debian's nodejs leaves it to the npm package; other node builds bring their own
command -v npm >/dev/null 2>&1 || missing+=(npm)
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
