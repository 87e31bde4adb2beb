// Writing a scene document (scene_json.h): SceneWriter runs the field table
// of scene_fields.h over a Scenario and sets each member; routes are written
// as their vertex list "points".

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "dtmpc/io/strict_json.h"

#include "scene_fields.h"
#include "scene_json.h"

namespace dtmpc::internal {
namespace {

using namespace scene_fields;

json points_json(const std::vector<Eigen::Vector2d>& points) {
  json out = json::array();
  for (const Eigen::Vector2d& p : points) out.push_back(json::array({p.x(), p.y()}));
  return out;
}

class SceneWriter {
 public:
  explicit SceneWriter(json* root) : current_(root) {}

  void text(const char* key, const std::string& v, Presence, const TextCheck& = {}) { set(key, v); }
  void number(const char* key, const double& v, Presence, const Check&) { set(key, v); }
  void optional_number(const char* key, const std::optional<double>& v, const Check&) {
    if (v) set(key, *v);
  }
  void boolean(const char* key, const bool& v) { set(key, v); }
  const RouteSpec* route(const char* key, const std::string& id, const RouteCheck& = {}) {
    set(key, id);
    return nullptr;
  }
  const RouteSpec* route_named(const std::string&) const { return nullptr; }
  void along(const char* key, const double& v, const RouteSpec*, double = 0.0, const Check& = {}) {
    set(key, v);
  }
  void points(const char* key, const std::vector<Eigen::Vector2d>& v, std::size_t,
              const PointsCheck& = {}) {
    set(key, points_json(v));
  }
  void geometry(const RouteSpec& spec) {
    if (!spec.route) {
      throw std::invalid_argument("scenario_to_json: route '" + spec.id + "' is null");
    }
    set("points", points_json(spec.route->vertices()));
  }
  template <class K>
  void kind(const char* key, const K& v, const KindNames<K>& kinds) {
    set(key, kinds.name_of(v));
  }
  template <class K, class Body>
  void when(K type, K k, Body&& body) {
    if (type == k) body();
  }
  template <class Body>
  void object(const char* key, Presence, Body&& body) {
    json* outer = current_;
    current_ = &((*current_)[key] = json::object());
    body();
    current_ = outer;
  }
  template <class T, class Body>
  void list(const char* key, const std::vector<T>& items, Presence, Body&& body) {
    json* outer = current_;
    json& array = (*current_)[key] = json::array();
    for (const T& item : items) {
      array.push_back(json::object());
      current_ = &array.back();
      body(item);
    }
    current_ = outer;
  }
  void relation(bool, const std::string&) {}
  void editor_hint(const char*) {}
  void external(const char*) {}
  template <class T, class Read, class Write>
  void document(const char* key, const T& v, Read, Write write) {
    set(key, write(v));
  }
  template <class T, class Read, class Write>
  void optional_document(const char* key, const std::optional<T>& v, Read, Write write) {
    if (v) set(key, write(*v));
  }
  bool replays_trajectory(const AgentSpec& a) const {
    return a.behavior.kind == AgentBehavior::Kind::kRecordedTrajectory;
  }
  void derived(std::initializer_list<const char*>, const std::string&) {}
  template <class T, class Body>
  void on_read(const T&, Body&&) {}

 private:
  template <class T>
  void set(const char* key, T&& v) {
    (*current_)[key] = std::forward<T>(v);
  }

  json* current_;
};

}  // namespace

json scene_to_json(const Scenario& s) {
  json doc = json::object();
  SceneWriter writer(&doc);
  scene_fields::visit_scene(writer, s);
  return doc;
}

}  // namespace dtmpc::internal
