# plot: SVG figures and markdown tables (dtmpc report, bench and campaign summaries).
dtmpc_area_library(plot
  axis.cc
  clip.cc
  figure.cc
  figure_layout.cc
  figure_svg.cc
  format.cc
  palette.cc
  svg_text.cc
  table.cc
)
target_link_libraries(dtmpc_plot PRIVATE dtmpc_io)
