# Figure and table library of `dtmpc report` (include/dtmpc/report/).

dtmpc_test(report_svg_plot_test
  svg_plot_test.cc
  svg_plot_sample_test.cc
  xml_check.cc
)
# The sample figures land beside the test binary for a person to look at.
target_compile_definitions(report_svg_plot_test PRIVATE
  DTMPC_REPORT_SAMPLE_DIR="${CMAKE_CURRENT_BINARY_DIR}")
