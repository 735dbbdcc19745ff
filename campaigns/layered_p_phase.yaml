# yaml-language-server: $schema=../docs/campaign.schema.json
# Layered peg-in-hole, P-phase (paper 002, V-C and Table I, Fig. 6): uni-spiral against bi-spiral.
name: layered_p_phase
description: >
  25 trials each of the uni-spiral (task arm only) and the bi-spiral (both arms, split by the QP of eqs. 5-7)
  aligning a 200 mm peg with a 202 mm through-hole ring held by the assist arm; the same 25 peg position errors,
  uniform 0-5 mm from the ring's axis.
seed: 20250213
trials: 25                       # paper 002, V-C: 25 repetitions
scenario:
  from: layered_coil             # configs/scenarios/layered_coil.yaml
  geometry: {stage: p_phase}
initial_error:
  position: {kind: uniform_distance, max_mm: 5.0}   # paper 002, V-C: uniform 0-5 mm
limits:
  time_budget_s: 30.0            # the spiral to 7 mm takes 15.4 s, plus the approach and the push
  max_force_n: 100.0             # not stated: a collaborative arm's contact-force guard
  max_moment_nm: 30.0            # moments about the peg's top from a 0.1 m-radius part
trace_trials: [0]                # time series for Fig. 7 (both end-effector paths)
strategies:
  - from: layered
    label: uni
    params: {p_motion: uni, d_mode: none}
  - from: layered
    label: bi
    params: {p_motion: bi, d_mode: none}
reference:
  source: "Lee et al. (paper 002), V-C and Table I"
  strategies:
    uni: {success_rate: 1.0, mean_time_s: 10.97,
          values: {joint_power_task_w: 1.13, joint_power_assist_w: 0.12, joint_power_total_w: 1.25}}
    bi: {success_rate: 1.0, mean_time_s: 11.64,
         values: {joint_power_task_w: 0.48, joint_power_assist_w: 0.31, joint_power_total_w: 0.79}}
  table:
    relative change in total joint power: {values: {relative_change: -0.368}}
