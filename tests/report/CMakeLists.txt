# Figure and table library of `dtmpc report` (include/dtmpc/report/).

dtmpc_test(report_svg_plot_test
  svg_plot_test.cc
  svg_plot_sample_test.cc
  xml_check.cc
)
# The sample figures land beside the test binary for a person to look at.
target_compile_definitions(report_svg_plot_test PRIVATE
  DTMPC_REPORT_SAMPLE_DIR="${CMAKE_CURRENT_BINARY_DIR}")

# `dtmpc report` (include/dtmpc/eval/report.h): equation scanner on the real
# headers, bench JSON tables and a quick report into a temporary directory.
dtmpc_test(report_test
  report_test.cc
  xml_check.cc
)
target_compile_definitions(report_test PRIVATE DTMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
