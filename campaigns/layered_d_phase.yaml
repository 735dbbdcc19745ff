# yaml-language-server: $schema=../docs/campaign.schema.json
# Layered peg-in-hole, D-phase (paper 002, V-D and Table II): sync against async, the P-phase taken as done.
name: layered_d_phase
description: >
  25 trials each of sync (both arms command the identical spiral) and async (only the task arm spirals, the
  assist arm compliant in the plane), the peg already through the ring, peg and ring together offset from the
  coil's axis by 0-5 mm; p = 1.0 mm, v = 8.0 mm/s.
seed: 20250214
trials: 25                       # paper 002, V-D: 25 trials
scenario:
  from: layered_coil
  geometry: {stage: d_phase}     # paper 002, V-D: "it is assumed that the P-phase has already been completed"
initial_error:
  position: {kind: uniform_distance, max_mm: 5.0}   # not stated for the D-phase: the P-phase's 0-5 mm (V-C)
limits:
  time_budget_s: 30.0            # the spiral to 7 mm takes 19.2 s at 8 mm/s, plus the approach and the push
  max_force_n: 100.0             # not stated: a collaborative arm's contact-force guard
  max_moment_nm: 30.0            # moments about the peg's top from a 0.1 m-radius part
trace_trials: [0]
strategies:
  - from: layered
    label: sync
    params: {p_motion: none, d_mode: sync}
  - from: layered
    label: async
    params: {p_motion: none, d_mode: async}
reference:
  source: "Lee et al. (paper 002), V-D and Table II"
  strategies:
    sync: {success_rate: 0.92, note: "23/25: one false detection, one jam"}
    async: {success_rate: 1.0, note: "25/25"}
