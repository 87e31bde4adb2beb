// scenarios/schema.json and docs/scenarios.md against the loader: the schema
// lists exactly the keys the loader accepts, in every object, and the
// documented example loads.

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/solvers/backend_registry.h"

#include "scenario/scenario_test_util.h"

namespace dtmpc {
namespace {

using nlohmann::json;
using testing::defaults_document;
using testing::expect_scenario_error;
using testing::source_path;

const json& schema() {
  static const json s = read_json_file(source_path("scenarios/schema.json"));
  return s;
}

// Follows "$ref": "#/$defs/<name>" (a property may carry a description beside it).
const json& resolve(const json& node) {
  const auto ref = node.find("$ref");
  if (ref == node.end()) return node;
  const std::string prefix = "#/$defs/";
  const std::string target = ref->get<std::string>();
  EXPECT_EQ(target.rfind(prefix, 0), 0u) << target;
  return resolve(schema().at("$defs").at(target.substr(prefix.size())));
}

std::vector<std::string> schema_keys(const json& node) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : resolve(node).at("properties").items()) keys.push_back(key);
  std::sort(keys.begin(), keys.end());
  return keys;
}

std::vector<std::string> object_keys(const json& object) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : object.items()) {
    if (key != "$comment") keys.push_back(key);
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

// The accepted keys an unknown-key error lists.
std::vector<std::string> accepted_keys(const ScenarioError& e) {
  const std::string marker = "accepted keys: ";
  const std::size_t at = e.reason.find(marker);
  EXPECT_NE(at, std::string::npos) << e.what();
  std::vector<std::string> keys;
  if (at == std::string::npos) return keys;
  std::stringstream list(e.reason.substr(at + marker.size()));
  for (std::string key; std::getline(list, key, ',');) {
    keys.push_back(key.substr(key.find_first_not_of(' ')));
  }
  return keys;
}

constexpr const char* kBogus = "not_a_key";

// Walks `instance` (an object or array inside `document` at `pointer`) with its
// schema node. For every object: the instance uses only schema keys (all of
// them when `complete`), and the loader, given the document with one extra
// key there, rejects exactly that key and lists exactly the schema's keys.
template <class Load>
void walk(const json& document, const json& instance, const json& node, const std::string& pointer,
          bool complete, const Load& load) {
  const json& s = resolve(node);
  if (instance.is_array()) {
    if (!s.contains("items") || !s.at("items").is_object()) return;  // e.g. [x, y] pairs
    for (std::size_t i = 0; i < instance.size(); ++i) {
      walk(document, instance[i], s.at("items"), pointer + "/" + std::to_string(i), complete, load);
    }
    return;
  }
  if (!instance.is_object()) return;
  SCOPED_TRACE(pointer.empty() ? "(document)" : pointer);
  ASSERT_TRUE(s.contains("properties")) << "the schema has no object at " << pointer;
  const std::vector<std::string> keys = schema_keys(s);
  const std::vector<std::string> used = object_keys(instance);
  if (complete) {
    EXPECT_EQ(used, keys);
  } else {
    for (const std::string& k : used) {
      EXPECT_TRUE(std::binary_search(keys.begin(), keys.end(), k)) << k << " is not in the schema";
    }
  }
  json changed = document;
  changed[json::json_pointer(pointer)][kBogus] = 1;
  const ScenarioError e = expect_scenario_error([&] { load(changed); });
  EXPECT_EQ(e.path, pointer + "/" + kBogus) << e.what();
  EXPECT_EQ(accepted_keys(e), keys) << e.what();
  for (const auto& [key, value] : instance.items()) {
    if (key == "$comment" || !(value.is_object() || value.is_array())) continue;
    walk(document, value, s.at("properties").at(key), pointer + "/" + key, complete, load);
  }
}

TEST(Schema, IsDraft202012) {
  EXPECT_EQ(schema().at("$schema"), "https://json-schema.org/draft/2020-12/schema");
  EXPECT_EQ(schema().at("type"), "object");
  EXPECT_EQ(schema().at("additionalProperties"), false);
  EXPECT_EQ(schema().at("required"), json::array({"name", "routes", "ego"}));
}

// Every property of every object schema has a description, and every
// property that is not itself an object has its unit in brackets ("[m/s]",
// "[-]" for dimensionless).
void expect_described(const json& node, const std::string& where) {
  if (!node.is_object()) return;
  if (const auto props = node.find("properties"); props != node.end()) {
    for (const auto& [key, value] : props->items()) {
      const std::string at = where + "/" + key;
      const std::string description = value.value("description", "");
      EXPECT_FALSE(description.empty()) << at << " has no description";
      if (resolve(value).value("type", json()) != "object") {
        EXPECT_TRUE(description.find('[') != std::string::npos &&
                    description.find(']') != std::string::npos)
            << at << " has no [unit]: " << description;
      }
      expect_described(value, at);
    }
  }
  if (const auto items = node.find("items"); items != node.end()) {
    expect_described(*items, where + "[]");
  }
}

TEST(Schema, EveryPropertyHasADescriptionWithUnits) {
  expect_described(schema(), "");
  for (const auto& [name, def] : schema().at("$defs").items()) {
    expect_described(def, "$defs/" + name);
  }
}

TEST(Schema, ObjectsAllowCommentsAndNothingElse) {
  for (const auto& [name, def] : schema().at("$defs").items()) {
    if (!def.contains("properties")) continue;
    SCOPED_TRACE(name);
    EXPECT_EQ(def.value("additionalProperties", true), false);
    EXPECT_TRUE(def.at("patternProperties").contains("^\\$comment$"));
  }
}

TEST(Schema, ConfigSectionMatchesTheLoaderExactly) {
  // config_to_json writes every configurable key; the walk checks that the
  // schema has exactly these keys and that the loader accepts no other.
  const json config = config_to_json(RunConfig{});
  const json& node = schema().at("properties").at("config");
  walk(config, config, node, "", /*complete=*/true,
       [](const json& j) { config_from_json(j, "c.json", ""); });
  // defaults.json, which sets every key, is valid against the same walk.
  const json& defaults = defaults_document().at("config");
  walk(defaults, defaults, node, "", /*complete=*/true,
       [](const json& j) { config_from_json(j, "defaults.json", ""); });
}

// The example of docs/scenarios.md: the ```json block after the marker comment.
json docs_example() {
  std::ifstream in(source_path("docs/scenarios.md"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const std::size_t marker = doc.find("tests/scenario/schema_test.cc");
  EXPECT_NE(marker, std::string::npos);
  const std::size_t begin = doc.find("```json\n", marker);
  const std::size_t end = doc.find("```", begin + 8);
  EXPECT_NE(begin, std::string::npos);
  EXPECT_NE(end, std::string::npos);
  return json::parse(doc.substr(begin + 8, end - begin - 8));
}

TEST(Schema, SolverNamesAreTheBackendRegistry) {
  const json& solver =
      resolve(schema().at("$defs").at("config_loop")).at("properties").at("solver");
  EXPECT_EQ(solver.at("enum").get<std::vector<std::string>>(), solver_backend_names());
  // Every backend has its options section in the configuration.
  const json& config = schema().at("$defs").at("config").at("properties");
  for (const BackendInfo& b : solver_backends()) {
    EXPECT_TRUE(config.contains(b.options_section)) << b.name;
  }
}

TEST(Schema, ScenarioObjectsMatchTheLoader) {
  const json example = docs_example();
  walk(example, example, schema(), "", /*complete=*/false,
       [](const json& j) { scenario_from_json(j, defaults_document(), "example.json"); });
}

TEST(DocsExample, Loads) {
  const Scenario s = scenario_from_json(docs_example(), defaults_document(), "example.json");
  EXPECT_EQ(s.name, "occluded_crossing");
  EXPECT_EQ(s.config.loop.duration_s, 12.0);
  EXPECT_EQ(s.config.loop.sim_model, VehicleModelKind::kDynamic);
  EXPECT_EQ(s.config.solver.time_budget_s, 0.1);
  EXPECT_EQ(s.config.ocp.drive.weight, 1.5);
  ASSERT_EQ(s.agents.size(), 3u);
  EXPECT_FALSE(s.agents[2].real);
  EXPECT_EQ(s.agents[2].behavior.kind, AgentBehavior::Kind::kBrakeAtLastMoment);
  ASSERT_EQ(s.intersections.size(), 1u);
  EXPECT_EQ(s.intersections[0].kind, IntersectionSpec::Kind::kRightOfWay);
  // The junction: the ego route passes x = 45 m at s = 45 m, the crossing
  // route reaches y = 0 at s = 50 m.
  const Eigen::Vector2d ego_merge = s.route("main").route->frenet_to_cartesian(45.0, 0.0);
  const Eigen::Vector2d cross_merge = s.route("cross").route->frenet_to_cartesian(50.0, 0.0);
  EXPECT_NEAR((ego_merge - cross_merge).norm(), 0.0, 1e-6);
}

// A field added to a configuration or scenario struct changes its size: then
// config_json.cc / scene_fields.h, schema.json, defaults.json and
// docs/scenarios.md need the field too (equality is defaulted, except
// RouteSpec::operator== in scenario.h, which lists its fields).
TEST(Structs, SizesAreThoseTheLoaderKnows) {
#if defined(__x86_64__) && defined(__GLIBCXX__)
  EXPECT_EQ(sizeof(VehicleParams), 80u);
  EXPECT_EQ(sizeof(DriveCost), 24u);
  EXPECT_EQ(sizeof(ComfortCost), 80u);
  EXPECT_EQ(sizeof(MpccCost), 32u);
  EXPECT_EQ(sizeof(StopUncertainty), 32u);
  EXPECT_EQ(sizeof(OcpOptions), 376u);
  EXPECT_EQ(sizeof(SolverOptions), 56u);
  EXPECT_EQ(sizeof(IpoptOptions), 352u);
  EXPECT_EQ(sizeof(SlsqpOptions), 40u);
  EXPECT_EQ(sizeof(CeresOptions), 112u);
  EXPECT_EQ(sizeof(RiccatiIpmOptions), 112u);
  EXPECT_EQ(sizeof(SensorConfig), 56u);
  EXPECT_EQ(sizeof(PredictionConfig), 16u);
  EXPECT_EQ(sizeof(DecisionConfig), 40u);
  EXPECT_EQ(sizeof(LoopConfig), 72u);
  EXPECT_EQ(sizeof(RunConfig), 1264u);
  EXPECT_EQ(sizeof(RouteSpec), 64u);
  EXPECT_EQ(sizeof(EgoSpec), 72u);
  EXPECT_EQ(sizeof(AgentBehavior), 96u);
  EXPECT_EQ(sizeof(AgentSpec), 264u);
  EXPECT_EQ(sizeof(RecordedState), 40u);
  EXPECT_EQ(sizeof(GoalState), 120u);
  EXPECT_EQ(sizeof(CommonRoadOrigin), 136u);
  EXPECT_EQ(sizeof(OccluderSpec), 56u);
  EXPECT_EQ(sizeof(IntersectionSpec), 112u);
#else
  GTEST_SKIP() << "sizes are recorded for x86-64 libstdc++";
#endif
}

}  // namespace
}  // namespace dtmpc
