// Writes the seed corpora of the fuzz targets (tests/fuzz/) from the built-in scenarios:
//
//   make_seeds DIR    ->  DIR/scenario_loader/  every scenarios/*.json, alone and with overrides
//                         DIR/server_requests/  validate / save / run / compare / race bodies
//                         DIR/dds_samples/      the wire form (XCDR1) of each input message the
//                                               simulator sends for the scenario's first replan
//
// The input layout of each target is in its header comment. Exit 0, or 1 with the reason.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "dtmpc/dds/adapter.h"
#include "dtmpc/dds/types.h"
#include "dtmpc/planner/planner.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"
#include "dtmpc/solvers/backend_registry.h"

#include "cdr.h"

namespace fs = std::filesystem;
using namespace dtmpc;
using namespace dtmpc::dds;

namespace {

int written = 0;

void write(const fs::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + file.string());
  ++written;
}

std::string text_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <class T>
void write_sample(const fs::path& dir, const std::string& stem, int type, int scenario_index,
                  const T& sample) {
  const std::vector<std::uint8_t> wire = fuzz::write_cdr(TypeDescriptor<T>::get(), &sample);
  std::string bytes(1, static_cast<char>(type + 7 * scenario_index));
  bytes.append(wire.begin(), wire.end());
  write(dir / (stem + ".bin"), bytes);
}

void dds_seeds(const fs::path& dir, const std::string& name, int index) {
  const Scenario scenario = load_scenario(name);
  const RunConfig& cfg = scenario.config;
  const Planner helpers(scenario, make_solver(cfg.loop.solver, backend_options(cfg)));
  LoopSimulation sim(scenario, helpers);
  const LoopSimulation::Request& r = sim.begin_replan();
  {
    EgoMeasurement ego;
    ego.time_s = r.time_s;
    ego.state = r.perception.ego_state;
    ego.covariance[0] = ego.covariance[7] = 0.05 * 0.05;
    ego.covariance[21] = 0.05 * 0.05;
    ego.pinned = r.pinned;
    OwnedSample<msg::EgoState> m;
    encode(ego, kDefaultFrameId, m.get());
    write_sample(dir, name + "-ego", 0, index, *m);
  }
  {
    OwnedSample<msg::Odometry> m;
    m->header.frame_id = dds_string_dup(kDefaultFrameId);
    m->child_frame_id = dds_string_dup("base_link");
    m->pose.pose.position.x = r.perception.ego_state[0];
    m->pose.pose.position.y = r.perception.ego_state[1];
    m->pose.pose.orientation.w = 1.0;
    m->twist.twist.linear.x = r.perception.ego_state[3];
    write_sample(dir, name + "-odometry", 1, index, *m);
  }
  {
    OwnedSample<msg::ObjectList> m;
    encode(ObjectsMeasurement{r.time_s, r.perception.objects}, kDefaultFrameId, m.get());
    write_sample(dir, name + "-objects", 2, index, *m);
  }
  {
    std::vector<std::string> ids;
    for (const IntersectionSpec& x : scenario.intersections) ids.push_back(x.id);
    OwnedSample<msg::Visibility> m;
    encode(VisibilityMeasurement{r.time_s, r.perception.ego_visible_m,
                                 r.perception.crossing_visible_m},
           ids, kDefaultFrameId, m.get());
    write_sample(dir, name + "-visibility", 3, index, *m);
  }
  {
    OwnedSample<msg::RouteArray> m;
    encode(scenario.routes, 0.0, kDefaultFrameId, m.get());
    write_sample(dir, name + "-routes", 4, index, *m);
  }
  {
    OwnedSample<msg::ManeuverWeights> m;
    m->header.frame_id = dds_string_dup(kDefaultFrameId);
    m->weights._length = m->weights._maximum = 2;
    m->weights._buffer =
        static_cast<decltype(m->weights._buffer)>(dds_alloc(2 * sizeof(*m->weights._buffer)));
    m->weights._release = true;
    m->weights._buffer[0] = {dds_string_dup("group_a"), 0.7};
    m->weights._buffer[1] = {dds_string_dup("no_phantom"), 0.3};
    write_sample(dir, name + "-weights", 5, index, *m);
  }
  {
    PlannerStep step;
    step.time_s = r.time_s;
    step.note = "seed: no plan";
    OwnedSample<msg::Plan> m;
    encode(step, make_replan_record(step, 0, cfg), helpers.state_dim(), kDefaultFrameId, m.get());
    write_sample(dir, name + "-plan", 6, index, *m);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_seeds DIR\n";
    return 2;
  }
  using namespace std::string_literals;
  try {
    const fs::path root = argv[1];
    const fs::path loader = root / "scenario_loader", server = root / "server_requests",
                   dds_dir = root / "dds_samples";
    for (const fs::path& d : {loader, server, dds_dir}) fs::create_directories(d);
    const std::string directory = scenario_directory();
    const std::vector<std::string> names = list_scenarios(directory);
    const std::string overrides[] = {"\0costs.drive.weight=2.5\0loop.planner=conventional"s,
                                     "\0costs.comfort.accel_range_mps2=[-2,1]\0sensor.range_m=30"s,
                                     "\0solver.budget_mode=iterations\0horizon.pinned_steps=3"s};
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string& name = names[i];
      const std::string doc_text = text_of(fs::path(directory) / (name + ".json"));
      write(loader / (name + ".json"), doc_text);
      for (std::size_t k = 0; k < std::size(overrides); ++k) {
        write(loader / (name + "-set" + std::to_string(k)), doc_text + overrides[k]);
      }
      const nlohmann::json doc = parse_json_text(doc_text, name);
      const auto body = [&](char route, const nlohmann::json& j) {
        return std::string(1, route) + j.dump();
      };
      write(server / (name + "-validate"), body(0, doc));
      write(server / (name + "-save"), body(1, {{"document", doc}, {"overwrite", true}}));
      write(server / (name + "-run-doc"),
            body(2, {{"document", doc},
                     {"planner", "dt"},
                     {"backend", "ipopt"},
                     {"model", "kinematic"},
                     {"overrides", {{"solver.budget_mode", "iterations"}}},
                     {"label", "seed"},
                     {"realtime_factor", 0}}));
      write(server / (name + "-run-name"), body(2, {{"scenario", name}}));
      write(server / (name + "-compare"), body(3, {{"scenario", name}, {"backend", "slsqp"}}));
      write(server / (name + "-race"),
            body(4, {{"scenario", name}, {"backends", {"ipopt", "ceres"}}}));
      dds_seeds(dds_dir, name, static_cast<int>(i));
    }
    std::cout << "make_seeds: " << written << " seeds from " << names.size() << " scenarios in "
              << directory << " -> " << root.string() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "make_seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
