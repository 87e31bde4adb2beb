#pragma once
// The aggregate of a campaign (docs/campaigns.md): per scenario entry the
// episodes, collisions (with real or phantom objects, ego at fault or not),
// the Z-plan stop checks and their violations as an empirical rate with a
// Clopper-Pearson 95 % interval against alpha, fallback ticks, solver
// failures, comfort and the solve-time distribution.
//
// summary.json: {"campaign", "complete", "episodes_total", "episodes_done",
// "scenarios": [{"label", "scenario", "episodes", "completed", "errors",
// "collisions": {"total", "real": {"ego_at_fault", "not_at_fault"},
// "phantom": {...}}, "stop_checks", "stop_violations", "violation_rate",
// "violation_ci95": [low, high], "alpha", "compatible_with_alpha"
// (low <= alpha), "episodes_with_violation", "by_kind": {kind: {"checks",
// "violations", "violation_rate", "violation_ci95", "worst_excess_m"}},
// "replans", "solver_failures", "fallback_ticks", "ticks",
// "accepted_with_z_plan_slack", "comfort": {"max_decel_mps2",
// "rms_decel_mps2", "max_abs_jerk_mps3", "rms_jerk_mps3"},
// "solve_ms": {"median", "p99", "max", "count"}}]}.
// Everything but solve_ms (wall-clock) is a function of the episodes'
// records alone, so one spec gives the same summary from any executor.

#include <string>

#include <nlohmann/json.hpp>

#include "dtmpc/campaign/spec.h"
#include "dtmpc/campaign/store.h"

namespace dtmpc {

/// The summary of the episodes recorded in `store` (missing ones are left out
/// and "complete" is false).
nlohmann::json summarize_campaign(const CampaignSpec& spec, const CampaignStore& store);

/// The Markdown tables of a summary: the outcome table (identical across
/// executors) and the solve-time table.
std::string summary_markdown(const nlohmann::json& summary);

/// The plot of a summary: each scenario's empirical violation rate with its
/// Clopper-Pearson 95 % interval, against alpha (SVG).
std::string summary_plot_svg(const nlohmann::json& summary);

/// Writes DIR/summary.json, DIR/summary.md and DIR/violations.svg atomically;
/// returns the summary.
nlohmann::json write_campaign_summary(const CampaignSpec& spec, const CampaignStore& store);

}  // namespace dtmpc
