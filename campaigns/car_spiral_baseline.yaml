# yaml-language-server: $schema=../docs/campaign.schema.json
# The Archimedes spiral on CaR's scene and starts: a baseline paper 001 did not run.
name: car_spiral_baseline
description: >
  The spiral baseline and CaR from the same 30 starts as car_vertical's first 30 (16 mm peg, flexible-joint
  gripper, ±4 mm, tilt up to 5°).
seed: 20240701                   # car_vertical's seed: the same starts
trials: 30
scenario: car_16mm
initial_error:
  position: {kind: uniform_square, half_width_mm: 4.0}
  position_at: top               # paper 001, III-D: errors are "based on the top position of the peg" (robot side)
  orientation: {kind: cone, max_deg: 5.0}
limits:
  time_budget_s: 60.0            # the spiral covers π·r²/(p·v): 2.8 mm of the 5.7 mm it would need
  max_force_n: 50.0
  max_moment_nm: 5.0
strategies:
  - car
  - spiral_16mm
