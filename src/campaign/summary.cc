#include "dtmpc/campaign/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "dtmpc/campaign/audit.h"
#include "dtmpc/campaign/statistics.h"
#include "dtmpc/io/atomic_file.h"
#include "dtmpc/plot/figure.h"

namespace dtmpc {

using nlohmann::json;

namespace {

json rate_json(int violations, int checks, double alpha_ci) {
  const auto ci = clopper_pearson(violations, checks, alpha_ci);
  return {{"checks", checks},
          {"violations", violations},
          {"violation_rate",
           checks > 0 ? json(static_cast<double>(violations) / checks) : json(nullptr)},
          {"violation_ci95", {ci[0], ci[1]}}};
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string sci(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

json summarize_entry(const CampaignSpec& spec, const CampaignStore& store, int entry_index) {
  const CampaignEntry& entry = spec.entries[entry_index];
  int completed = 0, errors = 0, with_violation = 0, real_episodes = 0;
  int real_fault = 0, real_other = 0, phantom_fault = 0, phantom_other = 0;
  int replans = 0, failures = 0, fallback = 0, ticks = 0, slack = 0;
  double max_decel = 0.0, decel2 = 0.0, max_jerk = 0.0, jerk2 = 0.0;
  int jerk_samples = 0;
  std::vector<std::pair<std::string, StopCheckCount>> kinds;
  std::vector<double> solve_ms;
  double alpha = std::nan("");
  bool alpha_mixed = false;
  for (int i = 0; i < entry.episodes; ++i) {
    const EpisodeId id{entry_index, i, 0};
    if (!store.done(id)) continue;
    const json record = store.read(id);
    ++completed;
    if (record.value("status", "") != "ok") {
      ++errors;
      continue;
    }
    const double a_i = record.at("alpha").get<double>();
    if (std::isnan(alpha)) alpha = a_i;
    alpha_mixed = alpha_mixed || a_i != alpha;
    const EpisodeAudit a = audit_from_json(record.at("audit"), store.episode_path(id));
    bool real_contact = false;
    for (const ContactEvent& c : a.contacts) {
      if (c.real) {
        real_contact = true;
        ++(c.ego_at_fault ? real_fault : real_other);
      } else {
        ++(c.ego_at_fault ? phantom_fault : phantom_other);
      }
    }
    if (real_contact) ++real_episodes;
    if (kinds.empty())
      kinds = a.stop_checks;
    else {
      for (std::size_t k = 0; k < kinds.size(); ++k) {
        kinds[k].second.checks += a.stop_checks[k].second.checks;
        kinds[k].second.violations += a.stop_checks[k].second.violations;
        kinds[k].second.worst_excess_m =
            std::max(kinds[k].second.worst_excess_m, a.stop_checks[k].second.worst_excess_m);
      }
    }
    if (a.total_violations() > 0) ++with_violation;
    replans += a.replans;
    failures += a.solver_failures;
    fallback += a.fallback_ticks;
    ticks += a.ticks;
    slack += a.accepted_with_z_plan_slack;
    max_decel = std::max(max_decel, a.max_decel_mps2);
    decel2 += a.rms_decel_mps2 * a.rms_decel_mps2 * a.ticks;
    max_jerk = std::max(max_jerk, a.max_abs_jerk_mps3);
    jerk2 += a.rms_jerk_mps3 * a.rms_jerk_mps3 * std::max(0, a.ticks - 1);
    jerk_samples += std::max(0, a.ticks - 1);
    solve_ms.insert(solve_ms.end(), a.solve_ms.begin(), a.solve_ms.end());
  }
  int checks = 0, violations = 0;
  json by_kind = json::object();
  for (const auto& [kind, c] : kinds) {
    checks += c.checks;
    violations += c.violations;
    json k = rate_json(c.violations, c.checks, 0.05);
    k["worst_excess_m"] = c.checks > 0 ? json(c.worst_excess_m) : json(nullptr);
    by_kind[kind] = k;
  }
  json out = {{"label", entry.label},
              {"scenario", entry.scenario},
              {"episodes", entry.episodes},
              {"completed", completed},
              {"errors", errors}};
  out["collisions"] = {
      {"total", real_fault + real_other + phantom_fault + phantom_other},
      {"real", {{"ego_at_fault", real_fault}, {"not_at_fault", real_other}}},
      {"phantom", {{"ego_at_fault", phantom_fault}, {"not_at_fault", phantom_other}}},
      {"episodes_with_real_collision", real_episodes}};
  const json r = rate_json(violations, checks, 0.05);
  out["stop_checks"] = checks;
  out["stop_violations"] = violations;
  out["violation_rate"] = r["violation_rate"];
  out["violation_ci95"] = r["violation_ci95"];
  out["alpha"] = std::isnan(alpha) ? json(nullptr) : json(alpha);
  if (alpha_mixed) out["alpha_mixed"] = true;
  out["compatible_with_alpha"] =
      std::isnan(alpha) ? json(nullptr) : json(r["violation_ci95"][0].get<double>() <= alpha);
  out["episodes_with_violation"] = with_violation;
  out["by_kind"] = by_kind;
  out["replans"] = replans;
  out["solver_failures"] = failures;
  out["fallback_ticks"] = fallback;
  out["ticks"] = ticks;
  out["accepted_with_z_plan_slack"] = slack;
  out["comfort"] = {{"max_decel_mps2", max_decel},
                    {"rms_decel_mps2", ticks > 0 ? std::sqrt(decel2 / ticks) : 0.0},
                    {"max_abs_jerk_mps3", max_jerk},
                    {"rms_jerk_mps3", jerk_samples > 0 ? std::sqrt(jerk2 / jerk_samples) : 0.0}};
  out["solve_ms"] = {
      {"median", percentile(solve_ms, 0.5)},
      {"p99", percentile(solve_ms, 0.99)},
      {"max", solve_ms.empty() ? 0.0 : *std::max_element(solve_ms.begin(), solve_ms.end())},
      {"count", solve_ms.size()}};
  return out;
}

}  // namespace

json summarize_campaign(const CampaignSpec& spec, const CampaignStore& store) {
  json scenarios = json::array();
  int done = 0;
  for (int i = 0; i < static_cast<int>(spec.entries.size()); ++i) {
    scenarios.push_back(summarize_entry(spec, store, i));
    done += scenarios.back()["completed"].get<int>();
  }
  return {{"campaign", spec.name},
          {"complete", done == spec.total_episodes()},
          {"episodes_total", spec.total_episodes()},
          {"episodes_done", done},
          {"scenarios", scenarios}};
}

std::string summary_markdown(const json& summary) {
  std::ostringstream md;
  md << "# Campaign `" << summary.at("campaign").get<std::string>() << "`\n\n";
  md << summary.at("episodes_done").get<int>() << " of " << summary.at("episodes_total").get<int>()
     << " episodes" << (summary.at("complete").get<bool>() ? "" : " (incomplete)") << ".\n\n";
  md << "| scenario | episodes | errors | real collisions (ego at fault / not) | phantom "
        "collisions (ego at fault / not) | stop checks | violations | rate | CI95 | alpha | "
        "fallback ticks | solver failures | max decel [m/s^2] | RMS decel [m/s^2] | max jerk "
        "[m/s^3] | RMS jerk [m/s^3] |\n";
  md << "|---|--:|--:|--:|--:|--:|--:|--:|---|--:|--:|--:|--:|--:|--:|--:|\n";
  for (const json& s : summary.at("scenarios")) {
    const json& c = s.at("collisions");
    const json& ci = s.at("violation_ci95");
    const json& comfort = s.at("comfort");
    md << "| " << s.at("label").get<std::string>() << " | " << s.at("completed").get<int>() << " | "
       << s.at("errors").get<int>() << " | " << c.at("real").at("ego_at_fault").get<int>() << " / "
       << c.at("real").at("not_at_fault").get<int>() << " | "
       << c.at("phantom").at("ego_at_fault").get<int>() << " / "
       << c.at("phantom").at("not_at_fault").get<int>() << " | " << s.at("stop_checks").get<int>()
       << " | " << s.at("stop_violations").get<int>() << " | "
       << (s.at("violation_rate").is_null() ? "-" : sci(s.at("violation_rate").get<double>()))
       << " | [" << sci(ci[0].get<double>()) << ", " << sci(ci[1].get<double>()) << "] | "
       << (s.at("alpha").is_null() ? "-" : sci(s.at("alpha").get<double>())) << " | "
       << s.at("fallback_ticks").get<int>() << " | " << s.at("solver_failures").get<int>() << " | "
       << fixed(comfort.at("max_decel_mps2").get<double>(), 2) << " | "
       << fixed(comfort.at("rms_decel_mps2").get<double>(), 2) << " | "
       << fixed(comfort.at("max_abs_jerk_mps3").get<double>(), 1) << " | "
       << fixed(comfort.at("rms_jerk_mps3").get<double>(), 1) << " |\n";
  }
  md << "\nSolve time per replan (wall clock; depends on the machine and its load):\n\n";
  md << "| scenario | replans | median [ms] | p99 [ms] | max [ms] |\n|---|--:|--:|--:|--:|\n";
  for (const json& s : summary.at("scenarios")) {
    const json& t = s.at("solve_ms");
    md << "| " << s.at("label").get<std::string>() << " | " << t.at("count").get<int>() << " | "
       << fixed(t.at("median").get<double>(), 1) << " | " << fixed(t.at("p99").get<double>(), 1)
       << " | " << fixed(t.at("max").get<double>(), 1) << " |\n";
  }
  return md.str();
}

std::string summary_plot_svg(const json& summary) {
  plot::Figure fig;
  fig.set_title("Z-plan stop-constraint violations (Clopper-Pearson 95 %)")
      .set_x_label("scenario (in summary order)")
      .set_y_label("violation rate", "-")
      .set_legend(plot::LegendPosition::kTopRight);
  const json& scenarios = summary.at("scenarios");
  double top = 0.0;
  int i = 0;
  for (const json& s : scenarios) {
    ++i;
    const double lo = s.at("violation_ci95")[0], hi = s.at("violation_ci95")[1];
    top = std::max(top, hi);
    fig.add_line({i == 1 ? "95 % interval" : "", {1.0 * i, 1.0 * i}, {lo, hi}, "#1f77b4", 2.0});
    if (!s.at("violation_rate").is_null()) {
      fig.add_line({i == 1 ? "empirical rate" : "",
                    {1.0 * i},
                    {s.at("violation_rate").get<double>()},
                    "#d62728",
                    1.5,
                    false,
                    true});
    }
    if (!s.at("alpha").is_null()) {
      const double alpha = s.at("alpha").get<double>();
      top = std::max(top, alpha);
      fig.add_line(
          {i == 1 ? "alpha" : "", {i - 0.3, i + 0.3}, {alpha, alpha}, "#444444", 1.0, true});
    }
    fig.add_text(1.0 * i, hi, s.at("label").get<std::string>(),
                 {"#222222", 10.0, plot::TextAnchor::kStart, 6.0, 4.0});
  }
  fig.set_x_range(0.5, i + 0.5).set_y_range(0.0, top > 0.0 ? 1.15 * top : 1.0);
  return fig.to_svg();
}

json write_campaign_summary(const CampaignSpec& spec, const CampaignStore& store) {
  const json summary = summarize_campaign(spec, store);
  const std::filesystem::path dir(store.directory());
  write_file_atomically((dir / "summary.json").string(), summary.dump(1) + "\n");
  write_file_atomically((dir / "summary.md").string(), summary_markdown(summary));
  write_file_atomically((dir / "violations.svg").string(), summary_plot_svg(summary));
  return summary;
}

}  // namespace dtmpc
