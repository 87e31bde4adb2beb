// Reading CommonRoad files (commonroad/document.h): the samples, and bad
// files rejected with the file and the XML line.

#include "dtmpc/commonroad/document.h"

#include <gtest/gtest.h>

#include "commonroad_test_util.h"

namespace dtmpc::commonroad {
namespace {

using testing::sample;
using testing::two_lane_document;

int count_dynamic(const Document& d) {
  int n = 0;
  for (const Obstacle& o : d.obstacles) n += o.dynamic ? 1 : 0;
  return n;
}

// Expected counts: those of the samples' README, except the tutorials'
// lanelets (the README says 4; the files hold 3, ids 1 to 3).
TEST(ReadDocument, TheSamplesAsTheirReadmeDescribesThem) {
  struct Expected {
    const char* name;
    std::size_t lanelets;
    int dynamic, fixed;
  };
  for (const Expected& e :
       {Expected{"ZAM_Tutorial-1_1_T-1", 3, 1, 0}, Expected{"ZAM_Tutorial-1_2_T-1", 3, 2, 1},
        Expected{"FRA_Anglet-1_1_T-1", 20, 8, 0}, Expected{"USA_US101-4_1_T-1", 12, 22, 0}}) {
    SCOPED_TRACE(e.name);
    const Document d = read_document(sample(e.name));
    EXPECT_EQ(d.version, "2020a");
    EXPECT_DOUBLE_EQ(d.time_step_s, 0.1);
    EXPECT_EQ(d.lanelets.size(), e.lanelets);
    EXPECT_EQ(count_dynamic(d), e.dynamic);
    EXPECT_EQ(static_cast<int>(d.obstacles.size()) - count_dynamic(d), e.fixed);
    ASSERT_EQ(d.planning_problems.size(), 1u);
    for (const auto& [id, l] : d.lanelets) {
      EXPECT_GE(l.left.size(), 2u) << id;
      EXPECT_EQ(l.left.size(), l.right.size()) << id;
    }
  }
}

TEST(ReadDocument, FranceHasTwoMaximumSpeedSignsInMetresPerSecond) {
  const Document d = read_document(sample("FRA_Anglet-1_1_T-1"));
  ASSERT_EQ(d.signs.size(), 2u);
  for (const auto& [id, s] : d.signs) {
    ASSERT_TRUE(s.max_speed_mps) << id;
    EXPECT_NEAR(*s.max_speed_mps, 50.0 / 3.6, 1e-9) << id;
  }
}

TEST(ReadDocument, TutorialTrajectoryStatesFollowTheInitialState) {
  const Document d = read_document(sample("ZAM_Tutorial-1_1_T-1"));
  const Obstacle& o = d.obstacles.front();
  ASSERT_FALSE(o.trajectory.empty());
  EXPECT_EQ(o.trajectory.front().time_step, o.initial.time_step + 1);
  for (std::size_t i = 1; i < o.trajectory.size(); ++i) {
    EXPECT_GT(o.trajectory[i].time_step, o.trajectory[i - 1].time_step);
  }
}

TEST(ReadDocument, MalformedXmlNamesTheFileAndTheLine) {
  const ImportError e = testing::read_error(
      "<?xml version=\"1.0\"?>\n<commonRoad>\n<lanelet id=\"1\">\n"
      "</commonRoad>\n");
  EXPECT_EQ(e.file, "bad.xml");
  EXPECT_GT(e.line, 0);
  EXPECT_EQ(
      std::string(e.what()).rfind("bad.xml:" + std::to_string(e.line) + ": not well-formed", 0), 0u)
      << e.what();
}

TEST(ReadDocument, AnUnknownElementIsAnErrorWithItsLine) {
  std::string doc = two_lane_document("", "<time><exact>5</exact></time>");
  doc.insert(doc.find("<planningProblem"), "<bicycleLane id=\"9\"/>\n");
  const ImportError e = testing::read_error(doc);
  EXPECT_EQ(e.line, 5);
  EXPECT_NE(e.reason.find("unknown element <bicycleLane>"), std::string::npos) << e.what();
}

TEST(ReadDocument, ANonNumberIsAnErrorWithItsLine) {
  std::string doc = two_lane_document("", "<time><exact>5</exact></time>");
  const std::string at = "<velocity><exact>10</exact>";
  doc.replace(doc.find(at), at.size(), "<velocity><exact>fast</exact>");
  const ImportError e = testing::read_error(doc);
  EXPECT_EQ(e.line, 5);
  EXPECT_NE(e.reason.find("expected a finite number, got \"fast\""), std::string::npos) << e.what();
}

TEST(ReadDocument, AnEmptyOccupancySetIsAnErrorWithItsLine) {
  const std::string obstacle =
      "<dynamicObstacle id=\"5\"><type>car</type><shape><rectangle><length>4</length>"
      "<width>2</width></rectangle></shape><initialState><position><point><x>30</x><y>-1.75</y>"
      "</point></position><orientation><exact>0</exact></orientation><time><exact>0</exact>"
      "</time><velocity><exact>5</exact></velocity></initialState>\n"
      "<occupancySet/></dynamicObstacle>\n";
  const ImportError e =
      testing::read_error(two_lane_document(obstacle, "<time><exact>5</exact></time>"));
  EXPECT_EQ(e.line, 6);
  EXPECT_NE(e.reason.find("an <occupancySet> needs an <occupancy>"), std::string::npos) << e.what();
}

TEST(ReadDocument, ATrafficLightIsAWarningWithItsLine) {
  const Document d =
      read_document_text(two_lane_document("", "<time><exact>5</exact></time>",
                                           "<trafficLight id=\"40\"><cycle/></trafficLight>\n"),
                         "light.xml");
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_EQ(d.warnings[0].line, 5);
  EXPECT_NE(d.warnings[0].message.find("traffic light 40 is not supported"), std::string::npos);
}

TEST(ReadDocument, AReferenceToAMissingLaneletIsAnError) {
  std::string doc = two_lane_document("", "<time><exact>5</exact></time>");
  doc.insert(doc.find("<adjacentLeft"), "<successor ref=\"99\"/>");
  const ImportError e = testing::read_error(doc);
  EXPECT_EQ(e.line, 3);
  EXPECT_NE(e.reason.find("lanelet 99, which does not exist"), std::string::npos) << e.what();
}

TEST(ReadDocument, AMissingFileNamesThePath) {
  try {
    read_document("no/such/file.xml");
    FAIL() << "expected an ImportError";
  } catch (const ImportError& e) {
    EXPECT_EQ(e.file, "no/such/file.xml");
    EXPECT_NE(e.reason.find("cannot read"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dtmpc::commonroad
