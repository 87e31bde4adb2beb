#pragma once
// Shared helpers of the CommonRoad tests: the sample files, a small CommonRoad
// document (two straight lanes side by side, one planning problem) into which a
// test puts its own elements, and the error of reading a bad document.

#include <string>

#include <gtest/gtest.h>

#include "dtmpc/commonroad/document.h"

namespace dtmpc::commonroad::testing {

inline std::string sample(const std::string& name) {
  return std::string(DTMPC_COMMONROAD_DIR) + "/" + name + ".xml";
}

/// Lanelet 1: x in [0, 100] m, y in [-3.5, 0] (centre y = -1.75), heading +x;
/// lanelet 2: the same at y in [0, 3.5] (its same-direction left neighbour).
/// `obstacles` and `goal` (the children of <goalState>) are inserted as
/// given; the ego starts at (10, -1.75) with 10 m/s, heading 0, time step 0.
inline std::string two_lane_document(const std::string& obstacles, const std::string& goal,
                                     const std::string& extra = "") {
  auto bound = [](const char* name, double y) {
    return std::string("<") + name + "><point><x>0</x><y>" + std::to_string(y) +
           "</y></point><point><x>100</x><y>" + std::to_string(y) + "</y></point></" + name + ">";
  };
  return std::string(
             "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
             "<commonRoad timeStepSize=\"0.1\" commonRoadVersion=\"2020a\" "
             "benchmarkID=\"ZAM_Test-1_1_T-1\">\n") +
         "<lanelet id=\"1\">" + bound("leftBound", 0.0) + bound("rightBound", -3.5) +
         "<adjacentLeft ref=\"2\" drivingDir=\"same\"/></lanelet>\n" + "<lanelet id=\"2\">" +
         bound("leftBound", 3.5) + bound("rightBound", 0.0) +
         "<adjacentRight ref=\"1\" drivingDir=\"same\"/></lanelet>\n" + extra + obstacles +
         "<planningProblem id=\"7\"><initialState>"
         "<position><point><x>10</x><y>-1.75</y></point></position>"
         "<orientation><exact>0</exact></orientation><time><exact>0</exact></time>"
         "<velocity><exact>10</exact></velocity>"
         "<yawRate><exact>0</exact></yawRate><slipAngle><exact>0</exact></slipAngle>"
         "</initialState>\n<goalState>" +
         goal + "</goalState></planningProblem>\n</commonRoad>\n";
}

/// The ImportError of reading `text` as the file "bad.xml"; a test failure (and an empty error)
/// when it reads.
inline ImportError read_error(const std::string& text) {
  try {
    read_document_text(text, "bad.xml");
  } catch (const ImportError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an ImportError";
  return ImportError("", 0, "");
}

}  // namespace dtmpc::commonroad::testing
