# yaml-language-server: $schema=../docs/campaign.schema.json
# The correction angle of CaR swept over 2°-5° (paper 001, III-C: its preliminary experiment).
name: car_correction_angle
description: >
  CaR, vertical, with the orientation correction set to 2°, 3°, 4° and 5°, all from the same starts.
seed: 20240701
trials: 50                       # not stated for the preliminary experiment: 50 per angle (200 in all)
scenario: car_16mm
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
variants:
  - {name: 2°, params: {correction_deg: 2.0}}
  - {name: 3°, params: {correction_deg: 3.0}}
  - {name: 4°, params: {correction_deg: 4.0}}
  - {name: 5°, params: {correction_deg: 5.0}}
reference:
  source: "Hayami et al. (paper 001), III-C (the preliminary experiment's success rates)"
  strategies:
    CaR [2°]: {success_rate: 0.395}
    CaR [3°]: {success_rate: 0.364}
    CaR [4°]: {success_rate: 0.364}
    CaR [5°]: {success_rate: 0.351}
