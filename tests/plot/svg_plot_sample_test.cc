// Writes two sample figures into the build tree (DTMPC_REPORT_SAMPLE_DIR) so
// that a person can look at what `dtmpc report` figures look like:
//   sample_plot.svg  a speed profile with a sigma band and reference lines
//   sample_map.svg   an equal-aspect map with buildings and occupancy ellipses
// The data is synthetic (shaped like the phantom-pedestrian scenario), not a
// planner result.

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/plot/figure.h"
#include "dtmpc/plot/palette.h"

#include "test_util/xml_check.h"

#ifndef DTMPC_REPORT_SAMPLE_DIR
#error "DTMPC_REPORT_SAMPLE_DIR must name the directory for the sample figures"
#endif

namespace dtmpc::plot {
namespace {

std::string sample_path(const char* name) {
  return (std::filesystem::path(DTMPC_REPORT_SAMPLE_DIR) / name).string();
}

TEST(SampleFigure, WritesSpeedProfile) {
  std::vector<double> t, dtmpc, conventional, lo, hi;
  for (int k = 0; k <= 60; ++k) {
    const double tk = 0.1 * k;
    t.push_back(tk);
    // Both planners brake for the phantom until it is cleared at t = 0.3 s;
    // the conventional one keeps braking for the worst case.
    const double dt_brake = tk < 0.3 ? 1.5 * tk : 0.45 * std::exp(-(tk - 0.3) / 0.6);
    const double cv_brake = tk < 1.2 ? 3.0 * tk : 3.6 * std::exp(-(tk - 1.2) / 1.5);
    dtmpc.push_back(10.0 - dt_brake);
    conventional.push_back(10.0 - cv_brake);
    const double sigma = 0.08 + 0.05 * tk;
    lo.push_back(dtmpc.back() - 2.0 * sigma);
    hi.push_back(dtmpc.back() + 2.0 * sigma);
  }
  Figure fig;
  fig.set_title("Phantom pedestrian: ego speed")
      .set_x_label("time", "s")
      .set_y_label("speed", "m/s")
      .set_legend(LegendPosition::kBottomRight);
  fig.add_band({.label = "DT-MPC ±2σ",
                .x = t,
                .lower = lo,
                .upper = hi,
                .color = std::string(palette_color(0))});
  fig.add_line({.label = "DT-MPC", .x = t, .y = dtmpc});
  fig.add_line({.label = "conventional", .x = t, .y = conventional, .dashed = true});
  fig.add_vertical_line(0.3, "phantom cleared");
  fig.add_horizontal_line(10.0, "v_ref = 10 m/s", {.color = "#888888"});
  fig.add_text(1.2, conventional[12], "max. braking", {.dx_px = 6, .dy_px = 14});
  const std::string svg = fig.to_svg();
  ASSERT_TRUE(testing::parse_xml(svg).ok);
  write_svg_atomically(sample_path("sample_plot.svg"), svg);
  EXPECT_TRUE(std::filesystem::exists(sample_path("sample_plot.svg")));
}

TEST(SampleFigure, WritesEqualAspectMap) {
  Figure fig;
  fig.set_title("Occluded crossing (map)")
      .set_x_label("x", "m")
      .set_y_label("y", "m")
      .set_equal_aspect(true)
      .set_legend(LegendPosition::kTopLeft);
  const ShapeStyle building{.fill = "#d9d9d9", .stroke = "#7f7f7f", .label = "building"};
  fig.add_polygon({{5, 4}, {22, 4}, {22, 16}, {5, 16}}, building);
  fig.add_polygon({{30, 4.5}, {48, 4.5}, {48, 13}, {38, 13}, {38, 18}, {30, 18}},
                  {.fill = "#d9d9d9", .stroke = "#7f7f7f"});
  fig.add_polygon({{0, -3.5}, {60, -3.5}, {60, 3.5}, {0, 3.5}},
                  {.fill = "#f2f2f2", .stroke = "", .label = "road"});
  std::vector<double> x, y;
  for (int k = 0; k <= 25; ++k) {
    x.push_back(2.0 * k);
    y.push_back(-1.75 + 0.6 * std::exp(-std::pow((2.0 * k - 26.0) / 6.0, 2)));
  }
  // Predicted pedestrian occupancy, growing with the horizon.
  for (int k = 0; k < 4; ++k) {
    fig.add_ellipse(26.0 + 0.3 * k, 5.0 - 1.2 * k, 0.6 + 0.35 * k, 0.4 + 0.2 * k, -1.2,
                    {.fill = std::string(okabe_ito::kVermillion),
                     .stroke = std::string(okabe_ito::kVermillion),
                     .opacity = 0.25 - 0.05 * k,
                     .label = k == 0 ? "pedestrian (predicted)" : ""});
  }
  fig.add_line({.label = "ego path", .x = x, .y = y, .markers = true});
  fig.add_circle(0.0, -1.75, 1.2, {.fill = std::string(okabe_ito::kBlue), .stroke = "#003a5c"});
  fig.add_text(26.0, 7.5, "phantom", {.anchor = TextAnchor::kMiddle});
  fig.add_vertical_line(26.0, "crossing", {.color = std::string(okabe_ito::kVermillion)});
  const std::string svg = fig.to_svg(720, 360);
  ASSERT_TRUE(testing::parse_xml(svg).ok);
  const PlotLayout L = fig.layout(720, 360);
  EXPECT_NEAR(L.x_scale(), L.y_scale(), 1e-9 * L.x_scale());
  write_svg_atomically(sample_path("sample_map.svg"), svg);
  EXPECT_TRUE(std::filesystem::exists(sample_path("sample_map.svg")));
}

}  // namespace
}  // namespace dtmpc::plot
