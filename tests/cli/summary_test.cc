// The run summary text of `dtmpc run` (print_summary in src/cli/run_options.cc).

#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "run_options.h"

namespace dtmpc::cli {
namespace {

std::string printed(const RunSummary& s) {
  std::ostringstream out;
  print_summary(out, s);
  return out.str();
}

TEST(PrintSummary, AValueThatDoesNotExistIsNaWithoutAUnit) {
  RunSummary s;
  const double inf = std::numeric_limits<double>::infinity();
  s.min_true_gap_m = inf;  // no real agent
  s.min_clearance_m = inf;
  s.min_chance_margin_m = inf;
  s.min_z_plan_margin_m = inf;
  const std::string text = printed(s);
  EXPECT_NE(text.find("  min true gap          n/a (to real agents)\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  min clearance         n/a (circle-ellipse, planned)\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("  min chance margin     n/a (Z-plan n/a)\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("n/a m"), std::string::npos) << text;
}

TEST(PrintSummary, AFiniteValueKeepsItsUnit) {
  RunSummary s;
  s.min_true_gap_m = 3.456;
  s.min_clearance_m = 1.0;
  s.min_chance_margin_m = 0.25;
  s.min_z_plan_margin_m = -0.5;
  const std::string text = printed(s);
  EXPECT_NE(text.find("  min true gap          3.46 m (to real agents)\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("  min chance margin     0.25 m (Z-plan -0.50 m)\n"), std::string::npos)
      << text;
}

}  // namespace
}  // namespace dtmpc::cli
