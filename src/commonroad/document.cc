// CommonRoad 2020a XML -> commonroad::Document (document.h), with tinyxml2.

#include "dtmpc/commonroad/document.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <tinyxml2.h>

namespace dtmpc::commonroad {

ImportError::ImportError(std::string file_in, int line_in, std::string reason_in)
    : std::runtime_error(file_in + (line_in > 0 ? ":" + std::to_string(line_in) : "") + ": " +
                         reason_in),
      file(std::move(file_in)),
      line(line_in),
      reason(std::move(reason_in)) {}

std::vector<Eigen::Vector2d> Lanelet::centerline() const {
  std::vector<Eigen::Vector2d> c;
  for (std::size_t i = 0; i < left.size(); ++i) c.push_back(0.5 * (left[i] + right[i]));
  return c;
}

std::vector<Eigen::Vector2d> Lanelet::polygon() const {
  std::vector<Eigen::Vector2d> p = left;
  p.insert(p.end(), right.rbegin(), right.rend());
  return p;
}

double Lanelet::length() const {
  const std::vector<Eigen::Vector2d> c = centerline();
  double l = 0.0;
  for (std::size_t i = 1; i < c.size(); ++i) l += (c[i] - c[i - 1]).norm();
  return l;
}

namespace {

using tinyxml2::XMLElement;

// Maximum-speed sign ids of the 2020a sign catalogues (Germany/Zamunda and
// the CommonRoad scenario factory: 274; USA: R2-1); the value is in m/s.
const std::set<std::string> kMaxSpeedSigns = {"274", "R2-1"};

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  Document read(const std::string& text) {
    tinyxml2::XMLDocument xml;
    if (xml.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
      fail(xml.ErrorLineNum(), std::string("not well-formed XML: ") + xml.ErrorStr());
    }
    const XMLElement* root = xml.RootElement();
    if (root == nullptr) fail(0, "no root element");
    if (std::string(root->Name()) != "commonRoad") {
      fail(root->GetLineNum(),
           "root element <" + std::string(root->Name()) + ">: expected <commonRoad>");
    }
    doc_.file = file_;
    doc_.benchmark_id = required_attribute(root, "benchmarkID");
    doc_.version = required_attribute(root, "commonRoadVersion");
    if (doc_.version != "2020a") {
      warn(root->GetLineNum(), "commonRoadVersion \"" + doc_.version +
                                   "\": dtmpc reads format 2020a; elements that differ are "
                                   "reported as unknown");
    }
    doc_.time_step_s = attribute_number(root, "timeStepSize");
    if (!(doc_.time_step_s > 0.0)) fail(root->GetLineNum(), "timeStepSize must be > 0");
    for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string name = e->Name();
      if (name == "location" || name == "scenarioTags") continue;  // metadata
      if (name == "lanelet") {
        lanelet(e);
      } else if (name == "trafficSign") {
        traffic_sign(e);
      } else if (name == "trafficLight") {
        const std::string id = required_attribute(e, "id");
        doc_.traffic_lights[id] = e->GetLineNum();
        warn(e->GetLineNum(), "traffic light " + id +
                                  " is not supported: dtmpc does not model signal phases "
                                  "(ignored)");
      } else if (name == "intersection") {
        intersection(e);
      } else if (name == "staticObstacle" || name == "dynamicObstacle") {
        obstacle(e, name == "dynamicObstacle");
      } else if (name == "environmentObstacle") {
        warn(e->GetLineNum(),
             "environment obstacle " + attribute_or(e, "id", "?") +
                 " is not supported (buildings are not occluders of an imported scenario; "
                 "ignored)");
      } else if (name == "planningProblem") {
        planning_problem(e);
      } else {
        fail(e->GetLineNum(), "unknown element <" + name + "> in <commonRoad>");
      }
    }
    check_references();
    if (doc_.planning_problems.empty()) fail(root->GetLineNum(), "no <planningProblem>");
    return std::move(doc_);
  }

 private:
  [[noreturn]] void fail(int line, const std::string& reason) const {
    throw ImportError(file_, line, reason);
  }
  void warn(int line, const std::string& message) { doc_.warnings.push_back({line, message}); }

  static std::string attribute_or(const XMLElement* e, const char* name, const char* fallback) {
    const char* v = e->Attribute(name);
    return v ? v : fallback;
  }
  std::string required_attribute(const XMLElement* e, const char* name) const {
    const char* v = e->Attribute(name);
    if (v == nullptr) {
      fail(e->GetLineNum(), "<" + std::string(e->Name()) + "> needs the attribute " + name);
    }
    return v;
  }
  double parse_number(const char* text, int line, const std::string& what) const {
    if (text == nullptr) fail(line, what + ": expected a number, got nothing");
    std::string s(text);
    s.erase(0, s.find_first_not_of(" \t\r\n"));
    s.erase(s.find_last_not_of(" \t\r\n") + 1);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) {
      fail(line, what + ": expected a finite number, got \"" + s + "\"");
    }
    return v;
  }
  double attribute_number(const XMLElement* e, const char* name) const {
    return parse_number(required_attribute(e, name).c_str(), e->GetLineNum(),
                        "attribute " + std::string(name));
  }
  const XMLElement* child(const XMLElement* e, const char* name) const {
    const XMLElement* c = e->FirstChildElement(name);
    if (c == nullptr) {
      fail(e->GetLineNum(), "<" + std::string(e->Name()) + "> needs a <" + name + ">");
    }
    return c;
  }
  double number(const XMLElement* e) const {
    return parse_number(e->GetText(), e->GetLineNum(), "<" + std::string(e->Name()) + ">");
  }
  double child_number(const XMLElement* e, const char* name) const {
    return number(child(e, name));
  }
  // Checks that every child of `e` is one of `known`.
  void expect_children(const XMLElement* e, const std::set<std::string>& known) const {
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (!known.count(c->Name())) {
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(c->GetLineNum(), "unknown element <" + std::string(c->Name()) + "> in <" + e->Name() +
                                  "> (known: " + list + ")");
      }
    }
  }
  Eigen::Vector2d point(const XMLElement* p) const {
    expect_children(p, {"x", "y", "z"});
    return {child_number(p, "x"), child_number(p, "y")};
  }
  std::vector<Eigen::Vector2d> points(const XMLElement* bound) const {
    std::vector<Eigen::Vector2d> out;
    for (const XMLElement* p = bound->FirstChildElement("point"); p;
         p = p->NextSiblingElement("point")) {
      out.push_back(point(p));
    }
    return out;
  }
  // <exact> of a state value; an interval (an uncertain state) is refused.
  double exact(const XMLElement* e, const std::string& what) const {
    expect_children(e, {"exact", "intervalStart", "intervalEnd"});
    const XMLElement* x = e->FirstChildElement("exact");
    if (x == nullptr) {
      fail(e->GetLineNum(), what + " given as an interval: uncertain states are not supported");
    }
    return number(x);
  }
  Interval interval(const XMLElement* e) const {
    expect_children(e, {"exact", "intervalStart", "intervalEnd"});
    if (const XMLElement* x = e->FirstChildElement("exact")) {
      const double v = number(x);
      return {v, v};
    }
    const Interval i{child_number(e, "intervalStart"), child_number(e, "intervalEnd")};
    if (i.lo > i.hi) fail(e->GetLineNum(), "intervalStart exceeds intervalEnd");
    return i;
  }
  int time_step(const XMLElement* e, const std::string& what) const {
    const double t = exact(e, what);
    if (t != std::floor(t) || t < 0.0 || t > 1e9) {
      fail(e->GetLineNum(), what + ": a time step is an integer >= 0, got " + std::to_string(t));
    }
    return static_cast<int>(t);
  }
  static std::vector<Eigen::Vector2d> rectangle_corners(double length, double width,
                                                        const Eigen::Vector2d& center,
                                                        double orientation) {
    const Eigen::Vector2d u(std::cos(orientation), std::sin(orientation));
    const Eigen::Vector2d v(-u.y(), u.x());
    const double a = 0.5 * length, b = 0.5 * width;
    return {center + a * u + b * v, center - a * u + b * v, center - a * u - b * v,
            center + a * u - b * v};
  }

  void lanelet(const XMLElement* e) {
    expect_children(e, {"leftBound", "rightBound", "predecessor", "successor", "adjacentLeft",
                        "adjacentRight", "laneletType", "userOneWay", "userBidirectional",
                        "stopLine", "trafficSignRef", "trafficLightRef"});
    Lanelet l;
    l.id = required_attribute(e, "id");
    l.line = e->GetLineNum();
    if (doc_.lanelets.count(l.id)) fail(l.line, "duplicate lanelet id " + l.id);
    for (const char* side : {"leftBound", "rightBound"}) {
      const XMLElement* b = child(e, side);
      expect_children(b, {"point", "lineMarking"});
      (std::string(side) == "leftBound" ? l.left : l.right) = points(b);
    }
    if (l.left.size() < 2 || l.left.size() != l.right.size()) {
      fail(l.line, "lanelet " + l.id + ": its bounds need the same number (>= 2) of points, got " +
                       std::to_string(l.left.size()) + " and " + std::to_string(l.right.size()));
    }
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string name = c->Name();
      if (name == "predecessor") l.predecessors.push_back(required_attribute(c, "ref"));
      if (name == "successor") l.successors.push_back(required_attribute(c, "ref"));
      if (name == "adjacentLeft" || name == "adjacentRight") {
        const std::string dir = required_attribute(c, "drivingDir");
        if (dir == "same") {
          (name == "adjacentLeft" ? l.adjacent_left : l.adjacent_right) =
              required_attribute(c, "ref");
        } else if (dir != "opposite") {
          fail(c->GetLineNum(), "drivingDir must be \"same\" or \"opposite\", got \"" + dir + "\"");
        }
      }
      if (name == "trafficSignRef") l.traffic_signs.push_back(required_attribute(c, "ref"));
      if (name == "trafficLightRef") l.traffic_lights.push_back(required_attribute(c, "ref"));
      if (name == "stopLine") {
        warn(c->GetLineNum(), "lanelet " + l.id + ": stop lines are not supported (ignored)");
      }
      if (name == "userOneWay" || name == "userBidirectional") {
        warn(c->GetLineNum(), "lanelet " + l.id + ": <" + name +
                                  "> is not supported; every lanelet is for vehicles (ignored)");
      }
    }
    doc_.lanelet_order.push_back(l.id);
    doc_.lanelets.emplace(l.id, std::move(l));
  }

  void traffic_sign(const XMLElement* e) {
    expect_children(e, {"trafficSignElement", "position", "virtual"});
    TrafficSign s;
    s.id = required_attribute(e, "id");
    s.line = e->GetLineNum();
    if (doc_.signs.count(s.id)) fail(s.line, "duplicate traffic sign id " + s.id);
    for (const XMLElement* el = e->FirstChildElement("trafficSignElement"); el;
         el = el->NextSiblingElement("trafficSignElement")) {
      expect_children(el, {"trafficSignID", "additionalValue"});
      const XMLElement* id_e = child(el, "trafficSignID");
      const std::string id = id_e->GetText() ? id_e->GetText() : "";
      if (kMaxSpeedSigns.count(id)) {
        const double v = child_number(el, "additionalValue");
        if (!(v > 0.0)) fail(el->GetLineNum(), "a maximum speed must be > 0 m/s");
        s.max_speed_mps = s.max_speed_mps ? std::min(*s.max_speed_mps, v) : v;
      } else {
        warn(el->GetLineNum(), "traffic sign " + s.id + ": element " + id +
                                   " is not supported (only maximum speed, 274 / R2-1; "
                                   "ignored)");
      }
    }
    doc_.signs.emplace(s.id, s);
  }

  void intersection(const XMLElement* e) {
    expect_children(e, {"incoming", "crossing"});
    for (const XMLElement* in = e->FirstChildElement("incoming"); in;
         in = in->NextSiblingElement("incoming")) {
      expect_children(in, {"incomingLanelet", "successorsRight", "successorsStraight",
                           "successorsLeft", "isLeftOf"});
      Incoming inc;
      inc.lanelet = required_attribute(child(in, "incomingLanelet"), "ref");
      for (const XMLElement* s = in->FirstChildElement("successorsStraight"); s;
           s = s->NextSiblingElement("successorsStraight")) {
        inc.straight.push_back(required_attribute(s, "ref"));
      }
      doc_.incomings.push_back(inc);
    }
    warn(e->GetLineNum(), "intersection " + attribute_or(e, "id", "?") +
                              ": right-of-way rules are not modelled (the ego yields to no one "
                              "there unless a recorded vehicle is in its way)");
  }

  ObstacleState state(const XMLElement* e, bool initial) {
    expect_children(
        e, {"position", "orientation", "time", "velocity", "acceleration", "yawRate", "slipAngle",
            "steeringAngle", "rollAngle", "rollRate", "pitchAngle", "pitchRate", "jerk"});
    ObstacleState s;
    s.line = e->GetLineNum();
    const XMLElement* pos = child(e, "position");
    expect_children(pos, {"point", "rectangle", "circle", "polygon", "lanelet"});
    const XMLElement* p = pos->FirstChildElement("point");
    if (p == nullptr) {
      fail(pos->GetLineNum(),
           "an obstacle position given as a region (uncertain state) is not supported");
    }
    s.position = point(p);
    s.orientation_rad = exact(child(e, "orientation"), "orientation");
    s.time_step = time_step(child(e, "time"), "time");
    if (const XMLElement* v = e->FirstChildElement("velocity")) {
      s.velocity_mps = exact(v, "velocity");
    } else if (initial) {
      s.velocity_mps = 0.0;  // a static obstacle stands
    } else {
      fail(e->GetLineNum(), "a trajectory state needs a <velocity>");
    }
    return s;
  }

  void obstacle(const XMLElement* e, bool dynamic) {
    expect_children(e, {"type", "shape", "initialState", "trajectory", "occupancySet",
                        "initialSignalState", "signalSeries"});
    Obstacle o;
    o.id = required_attribute(e, "id");
    o.line = e->GetLineNum();
    o.dynamic = dynamic;
    for (const Obstacle& other : doc_.obstacles) {
      if (other.id == o.id) fail(o.line, "duplicate obstacle id " + o.id);
    }
    const XMLElement* type = child(e, "type");
    o.type = type->GetText() ? type->GetText() : "";
    const XMLElement* shape = child(e, "shape");
    expect_children(shape, {"rectangle", "circle", "polygon"});
    const XMLElement* rect = shape->FirstChildElement("rectangle");
    if (rect == nullptr || rect->NextSiblingElement() != nullptr ||
        rect->PreviousSiblingElement() != nullptr) {
      fail(shape->GetLineNum(), "obstacle " + o.id +
                                    ": only a single <rectangle> shape is supported (circles, "
                                    "polygons and shape groups are not)");
    }
    expect_children(rect, {"length", "width", "orientation", "center"});
    o.length_m = child_number(rect, "length");
    o.width_m = child_number(rect, "width");
    if (!(o.length_m > 0.0) || !(o.width_m > 0.0)) {
      fail(rect->GetLineNum(), "a rectangle needs length and width > 0");
    }
    if (const XMLElement* c = rect->FirstChildElement("orientation")) {
      o.shape_orientation_rad = number(c);
    }
    if (const XMLElement* c = rect->FirstChildElement("center")) o.shape_center = point(c);
    o.initial = state(child(e, "initialState"), true);
    if (const XMLElement* occ = e->FirstChildElement("occupancySet")) {
      fail(occ->GetLineNum(), "obstacle " + o.id +
                                  ": occupancy-set predictions are not supported (only recorded "
                                  "trajectories)");
    }
    for (const char* signal : {"initialSignalState", "signalSeries"}) {
      if (const XMLElement* s = e->FirstChildElement(signal)) {
        warn(s->GetLineNum(), "obstacle " + o.id + ": <" + signal +
                                  "> (indicators, lights) is not supported (ignored)");
      }
    }
    if (const XMLElement* traj = e->FirstChildElement("trajectory")) {
      if (!dynamic) fail(traj->GetLineNum(), "a static obstacle has no trajectory");
      expect_children(traj, {"state"});
      int last = o.initial.time_step;
      for (const XMLElement* s = traj->FirstChildElement("state"); s;
           s = s->NextSiblingElement("state")) {
        ObstacleState st = state(s, false);
        if (st.time_step <= last) {
          fail(st.line, "obstacle " + o.id + ": time steps must increase, got " +
                            std::to_string(st.time_step) + " after " + std::to_string(last));
        }
        last = st.time_step;
        o.trajectory.push_back(st);
      }
    } else if (dynamic) {
      warn(e->GetLineNum(), "dynamic obstacle " + o.id +
                                " has no trajectory: it exists at its initial time step only");
    }
    doc_.obstacles.push_back(std::move(o));
  }

  void goal_position(const XMLElement* pos, GoalState* g) {
    expect_children(pos, {"point", "rectangle", "circle", "polygon", "lanelet"});
    g->position_line = pos->GetLineNum();
    for (const XMLElement* c = pos->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string name = c->Name();
      if (name == "rectangle") {
        expect_children(c, {"length", "width", "orientation", "center"});
        const XMLElement* center = c->FirstChildElement("center");
        const XMLElement* orient = c->FirstChildElement("orientation");
        g->polygons.push_back(rectangle_corners(child_number(c, "length"), child_number(c, "width"),
                                                center ? point(center) : Eigen::Vector2d::Zero(),
                                                orient ? number(orient) : 0.0));
      } else if (name == "circle") {
        expect_children(c, {"radius", "center"});
        const XMLElement* center = c->FirstChildElement("center");
        const double r = child_number(c, "radius");
        if (!(r > 0.0)) fail(c->GetLineNum(), "a circle needs a radius > 0");
        g->circles.push_back({center ? point(center) : Eigen::Vector2d::Zero(), r});
      } else if (name == "polygon") {
        expect_children(c, {"point"});
        std::vector<Eigen::Vector2d> poly = points(c);
        if (poly.size() < 3) fail(c->GetLineNum(), "a polygon needs at least 3 points");
        g->polygons.push_back(std::move(poly));
      } else if (name == "lanelet") {
        g->lanelets.push_back(required_attribute(c, "ref"));
      } else {
        fail(c->GetLineNum(),
             "a goal position given as a <point> is not supported (a point "
             "has no area the ego could reach)");
      }
    }
  }

  void planning_problem(const XMLElement* e) {
    expect_children(e, {"initialState", "goalState"});
    PlanningProblem p;
    p.id = required_attribute(e, "id");
    p.line = e->GetLineNum();
    for (const PlanningProblem& other : doc_.planning_problems) {
      if (other.id == p.id) fail(p.line, "duplicate planning problem id " + p.id);
    }
    const XMLElement* init = child(e, "initialState");
    expect_children(init, {"position", "orientation", "time", "velocity", "acceleration", "yawRate",
                           "slipAngle"});
    const XMLElement* pos = child(init, "position");
    expect_children(pos, {"point"});
    p.position = point(child(pos, "point"));
    p.orientation_rad = exact(child(init, "orientation"), "orientation");
    p.time_step = time_step(child(init, "time"), "time");
    p.velocity_mps = exact(child(init, "velocity"), "velocity");
    if (p.velocity_mps < 0.0) fail(init->GetLineNum(), "the initial velocity must be >= 0");
    for (const XMLElement* gs = e->FirstChildElement("goalState"); gs;
         gs = gs->NextSiblingElement("goalState")) {
      expect_children(gs, {"position", "orientation", "time", "velocity"});
      GoalState g;
      g.line = gs->GetLineNum();
      if (const XMLElement* t = gs->FirstChildElement("time")) g.time_steps = interval(t);
      if (const XMLElement* v = gs->FirstChildElement("velocity")) g.velocity_mps = interval(v);
      if (const XMLElement* o = gs->FirstChildElement("orientation")) {
        g.orientation_rad = interval(o);
      }
      if (const XMLElement* ps = gs->FirstChildElement("position")) goal_position(ps, &g);
      p.goals.push_back(std::move(g));
    }
    if (p.goals.empty()) fail(p.line, "planning problem " + p.id + " has no <goalState>");
    doc_.planning_problems.push_back(std::move(p));
  }

  void check_references() const {
    auto lanelet_ref = [&](const std::string& id, int line, const std::string& what) {
      if (!doc_.lanelets.count(id))
        fail(line, what + " refers to lanelet " + id + ", which does not exist");
    };
    for (const auto& [id, l] : doc_.lanelets) {
      for (const auto& r : l.predecessors) lanelet_ref(r, l.line, "lanelet " + id);
      for (const auto& r : l.successors) lanelet_ref(r, l.line, "lanelet " + id);
      if (l.adjacent_left) lanelet_ref(*l.adjacent_left, l.line, "lanelet " + id);
      if (l.adjacent_right) lanelet_ref(*l.adjacent_right, l.line, "lanelet " + id);
      for (const auto& s : l.traffic_signs) {
        if (!doc_.signs.count(s)) {
          fail(l.line, "lanelet " + id + " refers to traffic sign " + s + ", which does not exist");
        }
      }
    }
    for (const Incoming& in : doc_.incomings) {
      lanelet_ref(in.lanelet, 0, "an intersection");
      for (const auto& s : in.straight) lanelet_ref(s, 0, "an intersection");
    }
    for (const PlanningProblem& p : doc_.planning_problems) {
      for (const GoalState& g : p.goals) {
        for (const auto& r : g.lanelets) lanelet_ref(r, g.position_line, "a goal position");
      }
    }
  }

  std::string file_;
  Document doc_;
};

}  // namespace

Document read_document_text(const std::string& text, const std::string& file) {
  return Reader(file).read(text);
}

Document read_document(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw ImportError(path, 0, "cannot read: " + ec.message());
  if (size > static_cast<std::uintmax_t>(kMaxCommonRoadFileBytes)) {
    throw ImportError(path, 0,
                      "oversized: " + std::to_string(size) + " bytes (limit " +
                          std::to_string(kMaxCommonRoadFileBytes) + ")");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ImportError(path, 0, "cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return read_document_text(text.str(), path);
}

}  // namespace dtmpc::commonroad
