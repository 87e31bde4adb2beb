// A small synthetic run log in the run-log schema (for unit tests of pure
// modules only; browser tests use logs written by dtmpc itself).
export function fakeRecord(i, { ts = 0.1, k = 2, N = 10, t0 = 0 } = {}) {
  const t = t0 + i * k * ts;
  const states = (dy) => Array.from({ length: N + 1 }, (_, j) => [10 + t * 10 + j, j > 2 * k ? dy * (j - 2 * k) : 0, 0, 10 - j * 0.1, 10 + t * 10 + j]);
  const inputs = Array.from({ length: N }, (_, j) => [0, -1 + 0.1 * j, 10]);
  return {
    index: i, t_s: t, accepted: true, ego_measured: [10 + t * 10, 0, 0, 10, 10 + t * 10],
    pinned_inputs: inputs.slice(0, k),
    plan: { shared_until_index: 2 * k, pinned_steps: k, state_layout: 'x,y,psi,v,s', input_layout: 'delta,a,s_dot',
      branches: [{ maneuver: 'brake', weight: 0.5, states: states(0), inputs }, { maneuver: 'go', weight: 0.5, states: states(0.2), inputs }] },
    z_plan: { start_index: 2 * k, stop_s_m: 30 + t, stop_sigma_m: 0.5, path: [[14, 0], [20, 0]] },
    weights: { brake: 0.5 + 0.01 * i, go: 0.5 - 0.01 * i },
    decision: 'existence: brake=0.5 go=0.5',
    chance_margins: [{ constraint: 'follow:phantom', index: 0, margin_m: 3 - i }, { constraint: 'follow:phantom', index: 1, margin_m: 2 - i }],
    collision_distance: [{ index: 0, min_distance: 2.5 }, { index: 1, min_distance: 1.5 }],
    verdict: { ok: true, label: 'ok', tolerance: 1e-6, max_violation: 0, within_tolerance: true, total_cost: 1,
      cost_by_family: {}, min_collision_distance: 1.5 },
    perception: { t_s: t, objects: [] }, truth: { ego: null, agents: [] }, predictions: [],
    min_clearance_m: 4, visible_until_s_m: null, yield_stop_s_m: null,
    solver: { name: 'ipopt', status: 'converged', iterations: 10 + i, solve_ms: 20 + i, variables: 100, constraints: 80 },
    ticks: [{ t_s: t, v_mps: 10, a_mps2: -1, s_m: 10 + t * 10 }, { t_s: t + ts, v_mps: 9.9, a_mps2: -1, s_m: 11 + t * 10 }],
    t_pin_s: k * ts,
  };
}

export function fakeLog(n = 5) {
  return {
    schema: 'dtmpc.run/2', scenario: 'fake', planner: 'dt', model: 'kinematic', solver: 'ipopt',
    config: { horizon: { sample_time_s: 0.1, num_steps: 10, pinned_steps: 2 }, safety: { risk_alpha: 0.05 } },
    world: { routes: [{ id: 'road', lane_half_width_m: 1.75, centerline_m: [[0, 0], [300, 0]] }],
      ego: { route: 'road', length_m: 4.5, width_m: 1.8, circle_offsets_m: [-1.5, 0, 1.5], circle_radius_m: 1.2 } },
    steps: Array.from({ length: n }, (_, i) => fakeRecord(i)),
    trajectory: [], summary: { collisions: 0 },
  };
}
