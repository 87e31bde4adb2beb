# The CommonRoad benchmark (eval/commonroad_benchmark.h): the scenario list,
# the summary, and `dtmpc commonroad-benchmark` end to end on the shipped
# BSD-3 samples (scenarios/commonroad/) and the format fixtures, its solution
# files validated with xmllint against CommonRoad's solution schema.
dtmpc_test(commonroad_benchmark_test commonroad_benchmark_test.cc)
target_compile_definitions(
  commonroad_benchmark_test
  PRIVATE DTMPC_BINARY="$<TARGET_FILE:dtmpc>"
          DTMPC_COMMONROAD_DIR="${PROJECT_SOURCE_DIR}/scenarios/commonroad"
          DTMPC_COMMONROAD_FIXTURES="${PROJECT_SOURCE_DIR}/tests/commonroad/fixtures")
add_dependencies(commonroad_benchmark_test dtmpc)

# The backend race (eval/solution_race.h): closed loops on scenarios/, seconds each.
dtmpc_test(eval_solution_race_test solution_race_test.cc)
