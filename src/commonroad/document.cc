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

// Obstacle types of the format (commonroad-io's ObstacleType): another
// value is an error there and here.
const std::set<std::string> kObstacleTypes = {"unknown",
                                              "car",
                                              "truck",
                                              "bus",
                                              "bicycle",
                                              "pedestrian",
                                              "priorityVehicle",
                                              "parkedVehicle",
                                              "constructionZone",
                                              "train",
                                              "roadBoundary",
                                              "motorcycle",
                                              "taxi",
                                              "building",
                                              "pillar",
                                              "median_strip"};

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
    doc_.root_line = root->GetLineNum();
    doc_.benchmark_id = required_attribute(root, "benchmarkID");
    // The version, read once: the branches below are where the formats differ.
    doc_.version = required_attribute(root, "commonRoadVersion");
    doc_.version_line = root->GetLineNum();
    if (doc_.version != "2018b" && doc_.version != "2020a") {
      fail(root->GetLineNum(), "commonRoadVersion \"" + doc_.version +
                                   "\" is not supported: dtmpc reads the formats 2018b and "
                                   "2020a (as commonroad-io's XML reader does)");
    }
    v2018b_ = doc_.version == "2018b";
    doc_.time_step_s = attribute_number(root, "timeStepSize");
    if (!(doc_.time_step_s > 0.0)) fail(root->GetLineNum(), "timeStepSize must be > 0");
    for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string name = e->Name();
      if (name == "lanelet") {
        lanelet(e);
      } else if (name == "planningProblem") {
        planning_problem(e);
      } else if (v2018b_ && name == "obstacle") {
        obstacle_2018b(e);
      } else if (!v2018b_ && (name == "location" || name == "scenarioTags")) {
        continue;  // metadata
      } else if (!v2018b_ && name == "trafficSign") {
        traffic_sign(e);
      } else if (!v2018b_ && name == "trafficLight") {
        const std::string id = required_attribute(e, "id");
        doc_.traffic_lights[id] = e->GetLineNum();
        warn(e->GetLineNum(), "traffic light " + id +
                                  " is not supported: dtmpc does not model signal phases "
                                  "(ignored)");
      } else if (!v2018b_ && name == "intersection") {
        intersection(e);
      } else if (!v2018b_ && (name == "staticObstacle" || name == "dynamicObstacle")) {
        obstacle(e, name == "dynamicObstacle");
      } else if (!v2018b_ && name == "environmentObstacle") {
        warn(e->GetLineNum(),
             "environment obstacle " + attribute_or(e, "id", "?") +
                 " is not supported (buildings are not occluders of an imported scenario; "
                 "ignored)");
      } else {
        fail(e->GetLineNum(), "unknown element <" + name + "> in <commonRoad> of format " +
                                  doc_.version + " (known: " +
                                  (v2018b_ ? "lanelet, obstacle, planningProblem"
                                           : "lanelet, trafficSign, trafficLight, intersection, "
                                             "staticObstacle, dynamicObstacle, "
                                             "environmentObstacle, planningProblem, location, "
                                             "scenarioTags") +
                                  ")");
      }
    }
    check_references();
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
  std::string text_of(const XMLElement* e) const {
    std::string s = e->GetText() ? e->GetText() : "";
    s.erase(0, s.find_first_not_of(" \t\r\n"));
    s.erase(s.find_last_not_of(" \t\r\n") + 1);
    return s;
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
  // An exact value or an interval ([lo, hi] with lo <= hi).
  Interval exact_or_interval(const XMLElement* e) const {
    expect_children(e, {"exact", "intervalStart", "intervalEnd"});
    if (const XMLElement* x = e->FirstChildElement("exact")) {
      const double v = number(x);
      return {v, v};
    }
    const Interval i{child_number(e, "intervalStart"), child_number(e, "intervalEnd")};
    if (i.lo > i.hi) fail(e->GetLineNum(), "intervalStart exceeds intervalEnd");
    return i;
  }
  Interval interval(const XMLElement* e) const { return exact_or_interval(e); }
  // <exact> of a value; an interval is refused naming `what`.
  double exact(const XMLElement* e, const std::string& what) const {
    expect_children(e, {"exact", "intervalStart", "intervalEnd"});
    const XMLElement* x = e->FirstChildElement("exact");
    if (x == nullptr) {
      fail(e->GetLineNum(), what + " given as an interval: only an exact value is supported here");
    }
    return number(x);
  }
  static bool whole_step(double t) { return t == std::floor(t) && t >= 0.0 && t <= 1e9; }
  int time_step(const XMLElement* e, const std::string& what) const {
    expect_children(e, {"exact", "intervalStart", "intervalEnd"});
    if (e->FirstChildElement("exact") == nullptr) {
      fail(e->GetLineNum(), what +
                                " given as an interval: a state at an uncertain time is not "
                                "supported (only exact time steps)");
    }
    const double t = exact(e, what);
    if (!whole_step(t)) {
      fail(e->GetLineNum(), what + ": a time step is an integer >= 0, got " + std::to_string(t));
    }
    return static_cast<int>(t);
  }

  // One primitive of a shape (rectangle, circle, polygon), as commonroad-io's
  // RectangleFactory / CircleFactory / PolygonFactory read it.
  ShapePart shape_part(const XMLElement* c) const {
    const std::string name = c->Name();
    ShapePart part;
    part.line = c->GetLineNum();
    if (name == "rectangle") {
      expect_children(c, {"length", "width", "orientation", "center"});
      part.kind = ShapePart::Kind::kRectangle;
      part.length_m = child_number(c, "length");
      part.width_m = child_number(c, "width");
      if (!(part.length_m > 0.0) || !(part.width_m > 0.0)) {
        fail(part.line, "a rectangle needs length and width > 0");
      }
      if (const XMLElement* o = c->FirstChildElement("orientation"))
        part.orientation_rad = number(o);
      if (const XMLElement* m = c->FirstChildElement("center")) part.center = point(m);
    } else if (name == "circle") {
      expect_children(c, {"radius", "center"});
      part.kind = ShapePart::Kind::kCircle;
      part.radius_m = child_number(c, "radius");
      if (!(part.radius_m > 0.0)) fail(part.line, "a circle needs a radius > 0");
      if (const XMLElement* m = c->FirstChildElement("center")) part.center = point(m);
    } else if (name == "polygon") {
      expect_children(c, {"point"});
      part.kind = ShapePart::Kind::kPolygon;
      part.vertices = points(c);
      if (part.vertices.size() >= 2 && part.vertices.front() == part.vertices.back()) {
        part.vertices.pop_back();  // the closing vertex
      }
      if (part.vertices.size() < 3) fail(part.line, "a polygon needs at least 3 distinct points");
      double area2 = 0.0;
      for (std::size_t i = 0; i < part.vertices.size(); ++i) {
        const Eigen::Vector2d& a = part.vertices[i];
        const Eigen::Vector2d& b = part.vertices[(i + 1) % part.vertices.size()];
        area2 += a.x() * b.y() - a.y() * b.x();
      }
      if (!(std::abs(area2) > 1e-12)) fail(part.line, "a polygon needs a non-zero area");
    } else {
      fail(part.line, "unknown shape <" + name + "> (known: rectangle, circle, polygon)");
    }
    return part;
  }
  // A <shape>: one primitive or several (a shape group).
  Shape shape(const XMLElement* e) const {
    expect_children(e, {"rectangle", "circle", "polygon"});
    Shape out;
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      out.push_back(shape_part(c));
    }
    if (out.empty()) fail(e->GetLineNum(), "a <shape> needs a rectangle, circle or polygon");
    return out;
  }

  void lanelet(const XMLElement* e) {
    if (v2018b_) {
      expect_children(e, {"leftBound", "rightBound", "predecessor", "successor", "adjacentLeft",
                          "adjacentRight", "speedLimit"});
    } else {
      expect_children(e, {"leftBound", "rightBound", "predecessor", "successor", "adjacentLeft",
                          "adjacentRight", "laneletType", "userOneWay", "userBidirectional",
                          "stopLine", "trafficSignRef", "trafficLightRef"});
    }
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
      if (name == "speedLimit") {
        // 2018b: the lanelet's maximum speed [m/s]; a maximum-speed sign of
        // this lanelet, as commonroad-io turns it into one.
        const double v = number(c);
        if (!(v > 0.0)) fail(c->GetLineNum(), "a <speedLimit> must be > 0 m/s");
        TrafficSign s;
        s.id = "speedLimit:" + l.id;
        s.line = c->GetLineNum();
        s.max_speed_mps = v;
        s.from_speed_limit = true;
        if (std::find(l.traffic_signs.begin(), l.traffic_signs.end(), s.id) !=
            l.traffic_signs.end()) {
          fail(c->GetLineNum(), "lanelet " + l.id + " has more than one <speedLimit>");
        }
        l.traffic_signs.push_back(s.id);
        doc_.signs.emplace(s.id, s);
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
      const std::string id = text_of(id_e);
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

  // An obstacle state, as commonroad-io's StateFactory reads it: position a
  // point or (uncertain) a region, orientation and velocity exact or
  // intervals, the time an exact step.
  ObstacleState state(const XMLElement* e, bool initial) {
    expect_children(
        e, {"position", "orientation", "time", "velocity", "acceleration", "yawRate", "slipAngle",
            "steeringAngle", "rollAngle", "rollRate", "pitchAngle", "pitchRate", "jerk"});
    ObstacleState s;
    s.line = e->GetLineNum();
    const XMLElement* pos = child(e, "position");
    expect_children(pos, {"point", "rectangle", "circle", "polygon", "lanelet"});
    if (const XMLElement* p = pos->FirstChildElement("point")) {
      if (p->NextSiblingElement() || p->PreviousSiblingElement()) {
        fail(pos->GetLineNum(), "a position is one <point> or one region");
      }
      s.position = point(p);
    } else {
      if (pos->FirstChildElement("lanelet")) {
        fail(pos->GetLineNum(),
             "an obstacle position given as lanelets is not supported (only "
             "a point or a rectangle, circle or polygon region)");
      }
      Shape region = shape(pos);
      if (region.size() != 1) {
        fail(pos->GetLineNum(),
             "an uncertain obstacle position given as a shape group is not supported (as in "
             "commonroad-io, whose occupancy of an uncertain state needs one rectangle, circle "
             "or polygon)");
      }
      s.position = region_center(region.front());
      s.position_region = std::move(region);
    }
    const Interval o = exact_or_interval(child(e, "orientation"));
    s.orientation_rad = o.mid();
    if (o.hi > o.lo) s.orientation_interval = o;
    s.time_step = time_step(child(e, "time"), "time");
    if (const XMLElement* v = e->FirstChildElement("velocity")) {
      const Interval vi = exact_or_interval(v);
      s.velocity_mps = vi.mid();
      if (vi.hi > vi.lo) s.velocity_interval = vi;
    } else if (initial) {
      s.velocity_mps = 0.0;  // a static obstacle stands
    } else {
      fail(e->GetLineNum(), "a trajectory state needs a <velocity>");
    }
    return s;
  }
  // The centre commonroad-io uses for a region (shape.center): a rectangle's
  // or circle's centre, a polygon's area centroid.
  static Eigen::Vector2d region_center(const ShapePart& p) {
    if (p.kind != ShapePart::Kind::kPolygon) return p.center;
    double a2 = 0.0;
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < p.vertices.size(); ++i) {
      const Eigen::Vector2d& u = p.vertices[i];
      const Eigen::Vector2d& w = p.vertices[(i + 1) % p.vertices.size()];
      const double cross = u.x() * w.y() - w.x() * u.y();
      a2 += cross;
      c += cross * (u + w);
    }
    return c / (3.0 * a2);
  }

  void occupancy_set(const XMLElement* set, Obstacle* o) const {
    expect_children(set, {"occupancy"});
    for (const XMLElement* oc = set->FirstChildElement("occupancy"); oc;
         oc = oc->NextSiblingElement("occupancy")) {
      expect_children(oc, {"shape", "time"});
      Occupancy occ;
      occ.line = oc->GetLineNum();
      occ.shape = shape(child(oc, "shape"));
      const Interval t = interval(child(oc, "time"));
      if (!whole_step(t.lo) || !whole_step(t.hi)) {
        fail(occ.line, "an occupancy's time steps are integers >= 0");
      }
      occ.first_step = static_cast<int>(t.lo);
      occ.last_step = static_cast<int>(t.hi);
      const int last =
          o->occupancies.empty() ? o->initial.time_step : o->occupancies.back().last_step;
      if (occ.first_step <= last) {
        fail(occ.line, "obstacle " + o->id + ": occupancy time steps must increase, got " +
                           std::to_string(occ.first_step) + " after " + std::to_string(last));
      }
      o->occupancies.push_back(std::move(occ));
    }
    if (o->occupancies.empty()) fail(set->GetLineNum(), "an <occupancySet> needs an <occupancy>");
  }

  void trajectory(const XMLElement* traj, Obstacle* o) {
    expect_children(traj, {"state"});
    int last = o->initial.time_step;
    for (const XMLElement* s = traj->FirstChildElement("state"); s;
         s = s->NextSiblingElement("state")) {
      ObstacleState st = state(s, false);
      if (st.time_step <= last) {
        fail(st.line, "obstacle " + o->id + ": time steps must increase, got " +
                          std::to_string(st.time_step) + " after " + std::to_string(last));
      }
      last = st.time_step;
      o->trajectory.push_back(st);
    }
  }

  // What both formats' obstacles share: id, type, shape, initial state and
  // (dynamic ones) a trajectory or an occupancy set.
  Obstacle obstacle_common(const XMLElement* e, bool dynamic) {
    Obstacle o;
    o.id = required_attribute(e, "id");
    o.line = e->GetLineNum();
    o.dynamic = dynamic;
    for (const Obstacle& other : doc_.obstacles) {
      if (other.id == o.id) fail(o.line, "duplicate obstacle id " + o.id);
    }
    const XMLElement* type = child(e, "type");
    o.type = text_of(type);
    if (!kObstacleTypes.count(o.type)) {
      std::string list;
      for (const std::string& k : kObstacleTypes) list += (list.empty() ? "" : ", ") + k;
      fail(type->GetLineNum(),
           "obstacle " + o.id + ": unknown type \"" + o.type + "\" (known: " + list + ")");
    }
    o.shape = shape(child(e, "shape"));
    o.initial = state(child(e, "initialState"), true);
    const XMLElement* traj = e->FirstChildElement("trajectory");
    const XMLElement* occ = e->FirstChildElement("occupancySet");
    if (!dynamic && (traj || occ)) {
      fail((traj ? traj : occ)->GetLineNum(),
           "a static obstacle has no " + std::string(traj ? "trajectory" : "occupancy set"));
    }
    if (traj && occ) {
      fail(occ->GetLineNum(), "obstacle " + o.id + " has both a trajectory and an occupancy set");
    }
    if (traj) trajectory(traj, &o);
    if (occ) occupancy_set(occ, &o);
    if (o.shape.size() > 1) {
      std::vector<const ObstacleState*> all = {&o.initial};
      for (const ObstacleState& st : o.trajectory) all.push_back(&st);
      for (const ObstacleState* st : all) {
        if (st->uncertain()) {
          fail(st->line, "obstacle " + o.id +
                             ": an uncertain state of a shape group is not supported (as in "
                             "commonroad-io, whose enclosing occupancy needs one primitive)");
        }
      }
    }
    if (dynamic && !traj && !occ) {
      warn(e->GetLineNum(), "dynamic obstacle " + o.id +
                                " has no trajectory: it exists at its initial time step only");
    }
    return o;
  }

  void obstacle(const XMLElement* e, bool dynamic) {
    expect_children(e, {"type", "shape", "initialState", "trajectory", "occupancySet",
                        "initialSignalState", "signalSeries"});
    Obstacle o = obstacle_common(e, dynamic);
    for (const char* signal : {"initialSignalState", "signalSeries"}) {
      if (const XMLElement* s = e->FirstChildElement(signal)) {
        warn(s->GetLineNum(), "obstacle " + o.id + ": <" + signal +
                                  "> (indicators, lights) is not supported (ignored)");
      }
    }
    doc_.obstacles.push_back(std::move(o));
  }

  // 2018b: <obstacle> with <role>static|dynamic</role>.
  void obstacle_2018b(const XMLElement* e) {
    expect_children(e, {"role", "type", "shape", "initialState", "trajectory", "occupancySet"});
    const XMLElement* role = child(e, "role");
    const std::string r = text_of(role);
    if (r != "static" && r != "dynamic") {
      fail(role->GetLineNum(), "obstacle " + attribute_or(e, "id", "?") + ": role \"" + r +
                                   "\" (expected static or dynamic)");
    }
    doc_.obstacles.push_back(obstacle_common(e, r == "dynamic"));
  }

  void goal_position(const XMLElement* pos, GoalState* g) {
    expect_children(pos, {"point", "rectangle", "circle", "polygon", "lanelet"});
    g->position_line = pos->GetLineNum();
    for (const XMLElement* c = pos->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string name = c->Name();
      if (name == "lanelet") {
        g->lanelets.push_back(required_attribute(c, "ref"));
      } else if (name == "point") {
        fail(c->GetLineNum(),
             "a goal position given as a <point> is not supported (a point "
             "has no area the ego could reach)");
      } else {
        g->shape.push_back(shape_part(c));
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
  bool v2018b_ = false;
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
