# The figure and table library of `dtmpc report` (include/dtmpc/plot/).

dtmpc_test(plot_svg_plot_test
  svg_plot_test.cc
  svg_plot_sample_test.cc
  ../test_util/xml_check.cc
)
# The sample figures land beside the test binary for a person to look at.
target_compile_definitions(plot_svg_plot_test PRIVATE
  DTMPC_REPORT_SAMPLE_DIR="${CMAKE_CURRENT_BINARY_DIR}")
