# yaml-language-server: $schema=../docs/campaign.schema.json
# CaR with orientation correction, horizontal: gravity across the insertion axis (paper 001, III-C, III-D, Fig. 16).
name: car_horizontal
description: >
  50 trials of CaR, horizontal set-up (gravity across the insertion axis), same errors as car_vertical.
seed: 20240701                   # the same seed as car_vertical: its first 50 starts
trials: 50                       # paper 001, III-C: 50 horizontal trials
scenario:
  from: car_16mm
  geometry: {orientation: horizontal}
initial_error:
  position: {kind: uniform_square, half_width_mm: 4.0}
  position_at: top               # paper 001, III-D: errors are "based on the top position of the peg" (robot side)
  orientation: {kind: cone, max_deg: 5.0}
limits:
  time_budget_s: 40.0
  max_force_n: 50.0
  max_moment_nm: 5.0
strategies:
  - car
reference:
  source: "Hayami et al. (paper 001), III-D"
  strategies:
    CaR: {success_rate: 0.82}
