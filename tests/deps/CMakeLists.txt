# Link checks: each dependency is linked with a small real use, so a broken install fails here
# rather than deep inside the planner. Every test asserts a number that could fail.

# All tests of this directory carry the label "deps": `ctest --preset ci -L deps`.
set_property(DIRECTORY PROPERTY LABELS deps)

dtmpc_test(deps_ipopt_smoke_test ipopt_smoke_test.cc)
target_link_libraries(deps_ipopt_smoke_test PRIVATE PkgConfig::IPOPT)

dtmpc_test(deps_nlopt_smoke_test nlopt_smoke_test.cc)
target_link_libraries(deps_nlopt_smoke_test PRIVATE NLopt::nlopt_cxx)

dtmpc_test(deps_ceres_smoke_test ceres_smoke_test.cc)
target_link_libraries(deps_ceres_smoke_test PRIVATE Ceres::ceres)

# C code for smoke.idl from idlc (the function comes with find_package(CycloneDDS)); @final, as
# ROS 2 interop requires. The generated smoke.c is compiled into the consuming target.
idlc_generate(TARGET smoke_idl FILES smoke.idl DEFAULT_EXTENSIBILITY final)
dtmpc_test(deps_cyclonedds_smoke_test cyclonedds_smoke_test.cc)
target_link_libraries(deps_cyclonedds_smoke_test PRIVATE smoke_idl CycloneDDS::ddsc)

dtmpc_test(deps_httplib_json_smoke_test httplib_json_smoke_test.cc)
target_link_libraries(deps_httplib_json_smoke_test
  PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)

# Google Benchmark is not a GoogleTest: a benchmark executable, built by default and run by CTest,
# that exits non-zero unless its run reports one benchmark with the closed-form result.
add_executable(deps_benchmark_smoke benchmark_smoke.cc)
target_link_libraries(deps_benchmark_smoke PRIVATE dtmpc_warnings benchmark::benchmark)
add_test(NAME deps_benchmark_smoke COMMAND deps_benchmark_smoke --benchmark_min_time=0.01)
set_tests_properties(deps_benchmark_smoke PROPERTIES TIMEOUT 60)
