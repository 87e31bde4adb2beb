# Finds every dtmpc dependency among Debian 12 packages. Each lookup that fails
# stops the configure step with the name of the package that provides it, so
# `scripts/install-deps.sh` (or apt-get install <package>) is the fix.
include_guard(GLOBAL)
find_package(PkgConfig REQUIRED)

function(dtmpc_require found what package)
  if(NOT ${found})
    message(FATAL_ERROR
      "dtmpc: ${what} was not found. Install the Debian package '${package}' "
      "(scripts/install-deps.sh installs every dependency).")
  endif()
endfunction()

find_package(Eigen3 3.3 QUIET NO_MODULE)
dtmpc_require(Eigen3_FOUND "Eigen3" "libeigen3-dev")

pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
dtmpc_require(IPOPT_FOUND "Ipopt (pkg-config module 'ipopt')" "coinor-libipopt-dev")

find_package(NLopt QUIET CONFIG PATHS /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx NO_DEFAULT_PATH)
if(NOT TARGET NLopt::nlopt_cxx)
  find_package(NLopt QUIET CONFIG)
endif()
set(DTMPC_NLOPT_FOUND FALSE)
if(TARGET NLopt::nlopt_cxx)
  set(DTMPC_NLOPT_FOUND TRUE)
endif()
dtmpc_require(DTMPC_NLOPT_FOUND "NLopt with its C++ API (target NLopt::nlopt_cxx)" "libnlopt-cxx-dev")

find_package(Ceres QUIET)
dtmpc_require(Ceres_FOUND "Ceres Solver (ceres/jet.h and libceres)" "libceres-dev")

find_package(CycloneDDS QUIET)
dtmpc_require(CycloneDDS_FOUND "Cyclone DDS" "cyclonedds-dev")
find_program(DTMPC_IDLC idlc)
dtmpc_require(DTMPC_IDLC "the Cyclone DDS IDL compiler idlc" "cyclonedds-tools")

pkg_check_modules(HTTPLIB QUIET IMPORTED_TARGET cpp-httplib)
dtmpc_require(HTTPLIB_FOUND "cpp-httplib (pkg-config module 'cpp-httplib')" "libcpp-httplib-dev")

find_package(nlohmann_json 3.10 QUIET)
dtmpc_require(nlohmann_json_FOUND "nlohmann-json" "nlohmann-json3-dev")

find_package(tinyxml2 QUIET CONFIG)
dtmpc_require(tinyxml2_FOUND "tinyxml2 (the XML parser of the CommonRoad import)" "libtinyxml2-dev")

find_package(OpenSSL QUIET COMPONENTS Crypto)
dtmpc_require(OpenSSL_FOUND "OpenSSL's libcrypto (SHA-256 of the ROS 2 type hashes)" "libssl-dev")

find_package(Threads REQUIRED)

if(DTMPC_BUILD_TESTS)
  find_package(GTest QUIET)
  dtmpc_require(GTest_FOUND "GoogleTest" "libgtest-dev")
  find_package(benchmark QUIET)
  dtmpc_require(benchmark_FOUND "Google Benchmark" "libbenchmark-dev")
endif()
