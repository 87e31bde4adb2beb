// The paper's equations behind every drawn element (labels of the paper's
// LaTeX source; the code side is the equation map in
// docs/results.md section 6). Teaching mode shows `label`, `name` and `formula`
// with the element's value.
export const EQUATIONS = {
  route: { label: 'eq:frenet2cartesian', name: 'route centerline (Frenet frame)',
    formula: '(x, y) = T_F→C(s, d)' },
  ego: { label: 'eq:collision_ellipse', name: 'ego covered by three circles',
    formula: 'circle k centre = (x + o_k cos ψ, y + o_k sin ψ), radius r' },
  ellipse: { label: 'eq:projection', name: 'position uncertainty ellipse (occupancy)',
    formula: 'σ_u² = u Σ uᵀ; semi-axes σ_x,o, σ_y,o at the 1−α quantile' },
  ellipseEps: { label: 'eq:collision_ellipse', name: 'ε-inflated ellipse (circle–ellipse constraint)',
    formula: '√(((x_k−x_o)/(σ_x,o+r_k+ε))² + ((y_k−y_o)/(σ_y,o+r_k+ε))²) > 1' },
  existence: { label: 'eq:parameters_homotopy_free_planning_cost', name: 'existence probability → maneuver weight (F_DT)',
    formula: 'w_A = P(exists), w_B = 1 − P(exists)' },
  pinned: { label: 'eq:parameters_planning', name: 'pinned inputs ζ_1:k (executed during the solve)',
    formula: 'ζ = [ζ_0, ζ_1:k | ζ_k+1:2k | ζ_2k+1:n]' },
  shared: { label: 'eq:parameters_homotopy_free_planning', name: 'shared prefix C = ζ_k+1:2k (executed next)',
    formula: 'ζ* = [ζ_0, ζ_1:k, C = ζ_k+1:2k, CA = ζ_2k+1:n, CB = ζ_n+1:2n−2k]' },
  branch: { label: 'eq:parameters_homotopy_free_planning_cost', name: 'maneuver branch, weighted cost',
    formula: 'J* = w_A J_total(ζ*_A) + w_B J_total(ζ*_B)' },
  zplan: { label: 'eq:chance_constraints_braking', name: 'Z-plan: full braking fallback, stop position s_stop ~ N(μ, σ²)',
    formula: 's_stop = s + v²/(2 a_d);  σ²_stop = σ_s² + (v/a_d)² σ_v² + (v²/(2a_d²))² σ_a² (Lemma 1, 2)' },
  stopBand: { label: 'eq:cumulative_distribution_func', name: 'stop-position quantile band',
    formula: 'μ ± φ⁻¹(1−α) σ_stop' },
  visible: { label: 'eq:chance_constraints_braking', name: 'visible free distance s_vis',
    formula: 'P(ŝ_stop − s_vis + s_min ≤ 0 | 1_vis = 1) ≥ 1 − α' },
  follow: { label: 'eq:chance_constraints_braking_delta', name: 'follow-drive chance constraint',
    formula: 'P(ŝ_Δstop + s_min ≤ 0 | 1_stop = 1) ≥ 1 − α' },
  visibility: { label: 'eq:chance_constraints_braking', name: 'limited-visibility chance constraint',
    formula: 'P(ŝ_stop − s_vis + s_min ≤ 0 | 1_vis = 1) ≥ 1 − α' },
  yield: { label: 'eq:chance_constraints_braking_MP_general', name: 'yield (stop before the merge point) chance constraint',
    formula: 'P(ŝ_stop − s_MP + s_min ≤ 0 | 1_yield = 1) ≥ 1 − α' },
  right_of_way: { label: 'eq:chance_constraints_braking', name: 'right-of-way: stop within the visible distance',
    formula: 'P(ŝ_stop − s_vis + s_min ≤ 0) ≥ 1 − α; S_req (eq:intersection_required_deceleration) tests yielding' },
  clearance: { label: 'eq:collision_ellipse', name: 'circle–ellipse distance D (> 1 is clear)',
    formula: 'D = min_k,o √(((x_k−x_o)/(σ_x,o+r_k+ε))² + ((y_k−y_o)/(σ_y,o+r_k+ε))²)' },
  occupancy: { label: 'eq:projection', name: 'object occupancy along the ego route (s ± σ_lon)',
    formula: 'σ_lon² = λ_lon(Σ_o) = u_lon Σ_o u_lonᵀ' },
  speed: { label: 'eq:cost_driving_terms', name: 'speed (J_drive pulls v to v_des)', formula: 'J_drive = J_asym(v_i)' },
  accel: { label: 'eq:cost_comfort_terms', name: 'longitudinal acceleration u_a', formula: 'J_val(u_a) + J_ran(u_a)' },
  alat: { label: 'eq:cost_comfort_terms', name: 'lateral acceleration u_lat = v ψ̇', formula: 'J_val(u_lat) + J_ran(u_lat)' },
  jerk: { label: 'eq:cost_comfort_terms', name: 'jerk (finite difference of u_a)', formula: 'j_i = (u_a,i+1 − u_a,i)/t_s' },
  weights: { label: 'eq:parameters_homotopy_free_planning_cost', name: 'maneuver weights w from F_DT',
    formula: 'J* = Σ_m w_m J_total(ζ*_m)' },
  solver: { label: 'equ:decision_theoretic_opt_probl', name: 'solve of the decision-theoretic MPC problem',
    formula: 't_solve ≤ t_pin = k t_s (the k pinned inputs bridge the computation)' },
  st: { label: 'eq:parameters_homotopy_free_planning', name: 'path–time diagram: C, CA, CB',
    formula: 'ζ*_A = [ζ_0:k, ζ_k+1:2k, ζ_2k+1:n], ζ*_B = [ζ_0:k, ζ_k+1:2k, ζ_n+1:2n−2k]' },
  occluder: { label: 'eq:chance_constraints_braking', name: 'occluder (limits s_vis)', formula: 'hides the region behind it' },
  truth: { label: '—', name: 'ground truth (simulator), not seen by the planner', formula: 'phantom: perceived but real = false' },
};

/** Equation entry of a chance-constraint label ("follow:phantom" -> follow). */
export function constraintEquation(label, intersectionType) {
  const fam = String(label).split(':')[0];
  if (fam === 'yield' && intersectionType === 'right_of_way') return EQUATIONS.yield;
  return EQUATIONS[fam] || EQUATIONS.follow;
}
