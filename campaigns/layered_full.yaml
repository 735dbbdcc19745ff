# yaml-language-server: $schema=../docs/campaign.schema.json
# Layered peg-in-hole end to end (paper 002, Algorithm 1, Fig. 7a): bi-spiral P-phase, then async D-phase.
name: layered_full
description: >
  25 trials of Algorithm 1: the bi-spiral aligns the peg with the ring (peg error uniform 0-5 mm from the
  ring's axis), then the async D-phase guides peg and ring into the coil.
seed: 20250215
trials: 25                       # the paper's 25 trials per experiment
scenario:
  from: layered_coil
  geometry: {stage: full}
initial_error:
  position: {kind: uniform_distance, max_mm: 5.0}   # paper 002, V-C
limits:
  time_budget_s: 60.0            # both phases' spirals, approach and pushes
  max_force_n: 100.0             # not stated: a collaborative arm's contact-force guard
  max_moment_nm: 30.0            # moments about the peg's top from a 0.1 m-radius part
trace_trials: [0]
strategies:
  - layered                      # configs/strategies/layered.yaml: bi then async
