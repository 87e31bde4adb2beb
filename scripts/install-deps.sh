#!/usr/bin/env bash
# Installs exactly the Debian 12 packages dtmpc builds, tests and runs with.
# Idempotent: packages already installed are skipped, and apt-get runs only when
# something is missing. Used by README.md, .ci/run and docker/Dockerfile alike.
#
#   scripts/install-deps.sh            # build + test dependencies
#   DTMPC_SKIP_BROWSER=1 scripts/...   # skip chromium (browser tests only)
#   scripts/install-deps.sh --runtime  # only the shared libraries the dtmpc program loads (the
#                                      # runtime stage of docker/Dockerfile)
# The dashboard's npm packages (web/package-lock.json) are installed by the build
# (`npm ci` in the CMake target dtmpc_web), not here.
set -euo pipefail

# The shared libraries of the built `dtmpc` program (readelf -d: its NEEDED entries) and nothing
# else; apt adds what they depend on. Ceres is linked statically; its SuiteSparse and BLAS/LAPACK
# (ATLAS, as libceres-dev pulls it in) are loaded at run time. The runtime stage of
# docker/Dockerfile checks with ldd that nothing is missing.
runtime_packages=(
  coinor-libipopt1v5 libnlopt-cxx0 libcholmod3 libcxsparse3 libatlas3-base libgoogle-glog0v6
  libddsc0debian libcpp-httplib0.11 libtinyxml2-9 libstdc++6
)

packages=(
  build-essential g++ cmake ninja-build pkg-config git ca-certificates
  libeigen3-dev          # Eigen3
  coinor-libipopt-dev    # Ipopt (with MUMPS)
  libnlopt-cxx-dev       # NLopt (C++ API, SLSQP)
  libceres-dev           # Ceres solver + ceres/jet.h (automatic differentiation)
  cyclonedds-dev         # Cyclone DDS C library
  cyclonedds-tools       # idlc, ddsperf
  libssl-dev             # OpenSSL libcrypto: SHA-256 of the ROS 2 type hashes (src/dds/type_hash.cc)
  # Fast DDS 2.9 (ROS 2's default middleware) and its IDL generator, which runs on Java: the
  # interop test against a second DDS vendor (tests/dds/fastdds_interop_test.cc).
  libfastrtps-dev fastddsgen default-jre-headless
  libcpp-httplib-dev     # cpp-httplib
  nlohmann-json3-dev     # nlohmann-json
  libtinyxml2-dev        # tinyxml2: the XML parser of the CommonRoad import (src/commonroad)
  libxml2-utils          # xmllint: the test validating CommonRoad solution files against an XSD
  python3-jsonschema     # scripts/validate-json.py: the run log against docs/schema (CTest)
  libgtest-dev libgmock-dev  # GoogleTest
  libbenchmark-dev       # Google Benchmark
  slurm-wlm munge        # Slurm + munge: dtmpc campaign --slurm; the test starts a one-node cluster
  # clang 14 with its sanitizer and libFuzzer runtimes (only a recommendation of clang, hence
  # named): the sanitize preset, scripts/sanitize.sh and scripts/fuzz.sh (docs/robustness.md).
  clang libclang-rt-14-dev
  clang-format           # the style test of CTest (tests/style): clang-format --dry-run -Werror
  clang-tidy             # scripts/tidy.sh (.clang-tidy)
)
# Dashboard front end (web/): Node.js >= 18 with npm runs `npm ci` and the web
# build. A node/npm already on PATH (e.g. NodeSource's nodejs, which bundles npm)
# is used as it is: Debian's npm package would conflict with it.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)
# Browser tests and the README screenshot: Debian's chromium, driven headless by
# playwright-core (npm); its shared libraries and fonts come as its dependencies.
if [ -z "${DTMPC_SKIP_BROWSER:-}" ]; then
  packages+=(chromium)
fi
case "${1:-}" in
  "") ;;
  --runtime) packages=("${runtime_packages[@]}") ;;
  *) echo "usage: $0 [--runtime]" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install-deps: done"
