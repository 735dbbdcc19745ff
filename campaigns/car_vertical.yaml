# yaml-language-server: $schema=../docs/campaign.schema.json
# Contact and Rotation with orientation correction, vertical (paper 001, III-C and III-D, Fig. 14, 15, Table II).
name: car_vertical
description: >
  200 trials of CaR on a 16 mm peg into a 16.1 mm hole through the flexible-joint gripper, vertical:
  position error of the peg's top uniform over ±4 mm, tilt azimuth uniform in [0°, 360°), inclination uniform
  in [0°, 5°]; and the same draws with the position error at the tip instead, as pih drew them before.
seed: 20240701
trials: 200                      # paper 001, III-C: 200 repetitions
scenario: car_16mm               # configs/scenarios/car_16mm.yaml
initial_error:
  position: {kind: uniform_square, half_width_mm: 4.0}   # paper 001, III-C and Table II: ±4 mm
  position_at: top               # paper 001, III-D: "based on the top position of the peg ... the roots of the peg
                                 # (robot side)"; the tip is where the tilt then puts it
  orientation: {kind: cone, max_deg: 5.0}                # paper 001, III-C: inverted cone, apex at the peg tip
limits:
  time_budget_s: 40.0            # three failed attempts take 10-16 s here; the paper's third successes took 21.2 s
  max_force_n: 50.0              # not stated in paper 001: the safety stop of paper 000, IV
  max_moment_nm: 5.0
trace_trials: [0, 1, 2, 3, 5]    # time series for figure 9 (the peg-centre path while turning) and the contact
                                 # figures; trial 5 (error at top) is where a correction moved the rim from the
                                 # plate onto the hole's edge and the peg went in (picked from a run: a figure only)
strategies:
  - car                          # configs/strategies/car.yaml
variants:
  - name: error at top           # the paper's: the top's position is drawn
  - name: error at tip           # the same random numbers fixing the tip instead: the top then spreads wider
    initial_error: {position_at: tip}
reference:
  source: "Hayami et al. (paper 001), III-D and Table II"
  strategies:
    CaR [error at top]: {success_rate: 0.80, mean_time_s: 13.52, std_time_s: 7.52, note: "all 200 trials"}
  table:                         # Table II's rows and III-D's by-attempt figures
    within 2 mm: {success_rate: 1.0, mean_time_s: 7.89}
    within 4 mm: {success_rate: 0.889, mean_time_s: 11.5}
    all: {success_rate: 0.80, mean_time_s: 13.5}
    after first correction: {success_rate: 0.58}
    after second correction: {success_rate: 0.80}
    first attempt successes: {mean_time_s: 4.21}
    second attempt successes: {mean_time_s: 12.4}
    third attempt successes: {mean_time_s: 21.2}
