# The generator of docs/results.md behind `dtmpc report`
# (include/dtmpc/results/): equation scanner on the real headers, bench JSON
# tables and a quick report into a temporary directory.
dtmpc_test(results_report_test
  report_test.cc
  ../test_util/xml_check.cc
)
target_compile_definitions(results_report_test PRIVATE DTMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The paper's qualitative claims that docs/results.md reports as passing,
# rerun in the iterations budget mode (closed-loop runs of the shipped
# scenarios).
dtmpc_test(results_claims_test claims_test.cc)
