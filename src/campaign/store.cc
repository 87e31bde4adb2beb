#include "dtmpc/campaign/store.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "dtmpc/campaign/audit.h"
#include "dtmpc/io/atomic_file.h"
#include "dtmpc/sim/closed_loop.h"

namespace dtmpc {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json read_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    return json::parse(buffer.str());
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": not JSON: " + e.what());
  }
}

std::string campaign_file(const std::string& directory) {
  return (fs::path(directory) / "campaign.json").string();
}

std::string record_name(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d.json", index);
  return name;
}

}  // namespace

CampaignStore::CampaignStore(std::string directory, const CampaignSpec& spec)
    : directory_(std::move(directory)), spec_(spec) {
  std::error_code ec;
  fs::create_directories(fs::path(directory_) / "episodes", ec);
  if (ec) throw std::runtime_error(directory_ + ": cannot create: " + ec.message());
  const json mine = spec.to_json();
  const std::string file = campaign_file(directory_);
  if (fs::exists(file, ec)) {
    const json theirs = read_json(file);
    if (!theirs.contains("spec") || theirs["spec"] != mine) {
      throw std::runtime_error(directory_ +
                               " holds another campaign (its campaign.json differs from " +
                               spec.file + "); use another --out or remove it");
    }
  } else {
    write_file_atomically(file, json{{"spec", mine}, {"spec_file", spec.file}}.dump(1) + "\n");
  }
  for (const CampaignEntry& e : spec.entries) {
    fs::create_directories(fs::path(directory_) / "episodes" / e.label, ec);
    if (ec) throw std::runtime_error(directory_ + ": cannot create: " + ec.message());
  }
}

std::string CampaignStore::episode_path(const EpisodeId& id) const {
  return (fs::path(directory_) / "episodes" / spec_.entries.at(id.entry).label /
          record_name(id.index))
      .string();
}

bool CampaignStore::done(const EpisodeId& id) const {
  std::error_code ec;
  return fs::is_regular_file(episode_path(id), ec);
}

std::vector<EpisodeId> CampaignStore::missing(const std::vector<EpisodeId>& ids) const {
  std::vector<EpisodeId> out;
  for (const EpisodeId& id : ids) {
    if (!done(id)) out.push_back(id);
  }
  return out;
}

json CampaignStore::read(const EpisodeId& id) const { return read_json(episode_path(id)); }

void CampaignStore::write(const EpisodeId& id, const json& record) const {
  write_file_atomically(episode_path(id), record.dump() + "\n");
}

json run_episode(const CampaignSpec& spec, const EpisodeId& id) {
  const CampaignEntry& entry = spec.entries.at(id.entry);
  const auto t0 = std::chrono::steady_clock::now();
  json record = {{"label", entry.label},
                 {"scenario", entry.scenario},
                 {"episode", id.index},
                 {"factors", episode_factors(spec, id)}};
  try {
    const Scenario scenario = episode_scenario(spec, id);
    const RunResult run = run_closed_loop(scenario);
    record["status"] = "ok";
    record["alpha"] = scenario.config.ocp.risk_alpha;
    record["audit"] = audit_to_json(audit_run(scenario, run));
  } catch (const std::exception& e) {
    record["status"] = "error";
    record["error"] = e.what();
  }
  record["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return record;
}

CampaignStatus read_campaign_status(const std::string& directory) {
  std::error_code ec;
  const std::string file = campaign_file(directory);
  if (!fs::is_regular_file(file, ec)) {
    throw std::runtime_error(directory + ": not a campaign directory (no campaign.json)");
  }
  const json doc = read_json(file);
  CampaignStatus status;
  try {
    const json& spec = doc.at("spec");
    status.name = spec.at("name").get<std::string>();
    for (const json& e : spec.at("entries")) {
      CampaignStatus::Entry s;
      s.label = e.at("label").get<std::string>();
      s.episodes = e.at("episodes").get<int>();
      for (int i = 0; i < s.episodes; ++i) {
        const fs::path p = fs::path(directory) / "episodes" / s.label / record_name(i);
        if (!fs::is_regular_file(p, ec)) continue;
        ++s.done;
        if (read_json(p.string()).value("status", "") != "ok") ++s.errors;
      }
      status.entries.push_back(s);
    }
  } catch (const json::exception& e) {
    throw std::runtime_error(file + ": malformed: " + e.what());
  }
  return status;
}

}  // namespace dtmpc
