# yaml-language-server: $schema=../docs/campaign.schema.json
# What paper 000 leaves open about its spiral (IV-A, Table 2): it gives neither pitch nor speed, and its 228.1 s
# mean from starts within 0.6 mm implies p·v = π·(0.6²/2)/228.1 ≈ 0.0025 mm²/s, where pih's reasoned spiral has
# 0.08 mm × 2 mm/s = 0.16 mm²/s. This sweep slows the robot (one robot for both strategies: the spiral and the
# GA-SVM position vector move at its speed) from pih's 2 mm/s down to where p·v reaches the paper's implied value,
# pitch fixed at 0.08 mm (the capture width 2c bounds it); the default stays as reasoned.
# First: pih train configs/training/huang_circular.yaml   (the classifier is tested at every speed: training
# never moves the peg in the plane, so the speed is no part of the hash it was trained on)
name: huang_spiral_speed
description: >
  Archimedes spiral (pitch 0.08 mm) and the GA-SVM position vector on the 60 mm keyed peg, from the same 30
  starts within 0.6 mm (the first 10 of them at the two slowest speeds), with the robot's move speed 2, 0.5, 0.125
  and 0.03125 mm/s: spiral p·v 0.16, 0.04, 0.01 and 0.0025 mm²/s, the last the value the paper's 228.1 s implies.
seed: 20240602                   # huang_circular's: the same 30 starts as Table 2
trials: 30                       # paper 000, IV-A: 30 sets of experiments
scenario: keyed_60mm
initial_error:
  position: {kind: uniform_disc, radius_mm: 0.6}
limits:
  time_budget_s: 600.0           # the slowest spiral passes a 0.6 mm start after π·0.6²/0.0025 = 452 s, plus the
                                 # touch-down and the insertion; the position vector needs far less at any speed
  max_force_n: 50.0              # paper 000, IV
  max_moment_nm: 5.0             # paper 000, IV
strategies:
  - spiral_60mm
  - pv_ga_svm
variants:                        # ×1/4 in speed each: p·v 0.16/4^k, k = 0..3 (the last 0.0025 mm²/s)
  # Trials per speed. The sweep asks how the spiral's time grows as p·v falls: a start d from the hole is passed
  # after π·d²/(p·v), and each arm's table row sets its mean time beside π·mean(d²)/(p·v) of its own starts, so
  # the ratio of the two (the fit) is a property of each start, not of how many there are. A trial's cost grows
  # as 1/v: at 30 trials the two slowest speeds were 93 % of the sweep's simulated time. They run the first 10 of
  # the 30 starts (the same 10 as every other arm's first 10): their mean time is then known to about ±41 % (95 %
  # t interval; d² is uniform on the disc) against ±22 % at 30, still far apart on a grid whose times differ 4×.
  # The two fast arms, whose trials are cheap, keep Table 2's 30. Measured against the run of all 30 (rows of
  # the shared starts identical): mean time / π·mean(d²)/(p·v) 0.923 → 0.921 at 0.03125 mm/s, 0.930 → 0.927 at
  # 0.125; the slowest mean 229.8 s [183.8, 275.7] → 254.3 s [176.0, 332.6], both holding the paper's 228.1 s.
  - {name: 2 mm/s}               # the scenario as it is: pih's reasoned speed
  - {name: 0.5 mm/s, scenario: {robot: {move_speed_mm_s: 0.5}}}
  - {name: 0.125 mm/s, trials: 10, scenario: {robot: {move_speed_mm_s: 0.125}}}
  - {name: 0.03125 mm/s, trials: 10, scenario: {robot: {move_speed_mm_s: 0.03125}}}
reference:
  source: "Huang et al., IEEE Access (paper 000), Table 2 (its speed is not stated: printed beside every arm)"
  strategies:
    Archimedes spiral: {success_rate: 1.0, mean_time_s: 228.1, note: "Table 2: 'Yes'"}
    Position vector (GA-SVM): {accuracy: 0.9000, success_rate: 1.0, mean_time_s: 5.4, note: "Table 2: 'Yes'"}
