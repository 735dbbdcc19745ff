# What paper 000's square-stage results hinge on (pih sensitivity huang_square): the detectors' unstated
# thresholds and the turn. The blind search is left out (it uses no camera, and one of its trials simulates up to
# 150 s). The scene's own keys (camera noise, friction) are not screened here: the segmentation net's card ties it
# to the scenario it was trained on, so a point that changes the scene would need a net trained at that point.
# Every range below was fixed before the screening was run, from a stated judgement, never from the paper's outcome.
trials: 5                        # the campaign's first 5 starts at every point (paired)
trajectories: 4
levels: 4
seed: 2026
arms: [Dual monocular vision (ISSbDL), Dual monocular vision (morphology)]
factors:
  - key: params.min_rectangularity
    name: rectangularity
    low: 0.45
    high: 0.75
    reason: the detectors' unstated shape threshold (pih's 0.6) within ±25 % (judgement).
  - key: params.key_min_aspect
    name: key aspect
    low: 1.5
    high: 2.5
    reason: the unstated least length-to-width ratio of a key blob (pih's 2; the key is 50 x 18 mm) within ±25 % (judgement).
  - key: params.turn_speed_deg_s
    name: turn speed
    low: 7.5
    high: 30.0
    scale: log
    reason: the deflection turn's speed is not stated; half to twice the 15 deg/s taken (judgement).
  - key: params.press_n
    name: press force
    low: 6.0
    high: 14.0
    reason: the press on the gear face (10 N here, not stated) within ±40 % (judgement).
