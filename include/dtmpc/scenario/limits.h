#pragma once
// What the scenario loader accepts at most, so that every scenario that loads
// can be planned in bounded time and memory: a run's cost grows with its
// duration, the horizon, the integrator substeps, the solver budgets, the
// route geometry the sensor walks and the number of objects the OCP carries.
// Each limit comes with its reason, which the loader's error repeats;
// scenarios/schema.json states the same numbers (a test keeps them equal).
// The figures in the reasons were measured with the default configuration
// (kinematic model, Ipopt) on the 2-core reference machine.

namespace dtmpc::limits {

/// One limit: its value and why it is there.
struct Limit {
  double value;
  const char* reason;
};

/// loop.duration_s and the scenario's duration_s [s].
inline constexpr Limit kMaxDurationS{
    600.0,
    "a run keeps every replan for its log: 600 s are 3000 replans at the default interval, "
    "minutes of CPU and tens of MB"};
/// horizon.sample_time_s [s], from below: the run has duration_s / sample_time_s ticks.
inline constexpr Limit kMinSampleTimeS{
    0.01, "a run has duration_s / sample_time_s ticks, at most 60000 with the duration limit"};
/// horizon.num_steps.
inline constexpr Limit kMaxNumSteps{
    1000,
    "the NLP grows linearly with N: 1000 steps take ~0.6 s of CPU and ~70 MB per replan "
    "(100000 took 46 s and 2.1 GB)"};
/// integrator.substeps and loop.dynamic_substeps.
inline constexpr Limit kMaxSubsteps{
    20, "every substep is one more model evaluation per stage in every derivative evaluation"};
/// solver.time_budget_s and loop.initial_time_budget_s [s].
inline constexpr Limit kMaxTimeBudgetS{
    60.0, "a replan budget of more than a minute is not planning in real time"};
/// solver.max_iterations.
inline constexpr Limit kMaxIterations{
    3000, "Ipopt's own default limit; a replan that needs more has failed"};
/// sensor.visibility_step_m [m], from below.
inline constexpr Limit kMinVisibilityStepM{
    0.05, "each replan walks the visible distance in steps of this length"};
/// sensor.range_m [m].
inline constexpr Limit kMaxSensorRangeM{
    10000.0,
    "the longest route is 10000 m, so nothing farther can be seen; the visible distance bounds "
    "the plan (s_vis), and 1e308 made the NLP's numbers overflow"};
/// routes.
inline constexpr Limit kMaxRoutes{256, "every route is a spline the loader builds and keeps"};
/// Vertices of one route (given as points or built from segments).
inline constexpr Limit kMaxRouteVertices{
    100000, "projections onto a route search its vertices; 100000 are 10 km at 0.1 m spacing"};
/// Length of one route [m].
inline constexpr Limit kMaxRouteLengthM{
    10000.0, "the sensor walks a route in visibility_step_m steps on every replan"};
/// agents.
inline constexpr Limit kMaxAgents{
    256, "each agent is predicted over the horizon and adds rows and costs to every replan"};
/// Distinct hypothesis groups of uncertain agents (existence_probability < 1).
inline constexpr Limit kMaxHypothesisGroups{
    8, "each group is a maneuver branch of the OCP (Section V-E): the NLP grows with the branches"};
/// occluders.
inline constexpr Limit kMaxOccluders{256, "every line of sight is tested against every occluder"};
/// Vertices of all occluder polygons together.
inline constexpr Limit kMaxOccluderVertices{
    4096, "every line of sight is tested against every occluder edge"};
/// intersections.
inline constexpr Limit kMaxIntersections{64,
                                         "the sensor walks every crossing route on every replan"};

}  // namespace dtmpc::limits
