# yaml-language-server: $schema=../../docs/campaign.schema.json
# CI regression: the flexible-joint gripper (paper 001): CaR, and the contact estimate it starts from.
name: regression_car
description: CaR on the 16 mm peg (error at the top, ±4 mm, tilt within 5°) and the contact estimate, 20 starts.
seed: 104
trials: 20                       # about 50 s on 2 cores (0.1 ms steps)
scenario: car_16mm
initial_error:
  position: {kind: uniform_square, half_width_mm: 4.0}   # paper 001, III-C
  position_at: top               # paper 001, III-D
  orientation: {kind: cone, max_deg: 5.0}
limits:
  time_budget_s: 40.0            # as campaigns/car_vertical.yaml
  max_force_n: 50.0
  max_moment_nm: 5.0
strategies:
  - car
  - {name: contact_estimate, label: estimate}

# Written by `pih check --bless`; bless again after a deliberate change rather than editing the bands.
expect:
  blessed:
    run: /tmp/regrun/ref_car
    date: '2026-12-15T06:49:14+00:00'
    trials: 20
    seed: 104
    campaign_hash: c122951159eda82aa204f3753aaeef8c51788b51fad32d4c3950ed48593af22d
    code: {version: 0.1.0, commit: 4784443337a3e907387004fefea74f84dcf906ba, dirty: true, source_sha256: 53fa6c40362bb1eda9045d12b0a65ee7ff693e7942a750442f1ddd9f11adf3ce}
    versions: {mujoco: 4.0.1, numpy: 2.4.6}
    models: {}
    rows: regression_car.reference.jsonl
    confidence: 0.99
  arms:
    CaR:
      success_rate: [0.0, 0.65]
      mean_time_s: [0.0, 12.958]
      invalid_max: 4
      errors_max: 0
    estimate: {invalid_max: 4, errors_max: 0}
  comparisons:
  - name: 'Table II: CaR succeeds as often from tops within 2 mm as from the rest'
    metric: success
    a: CaR
    relation: '>='
    b: CaR
    within: {field: initial_error.top_distance_mm, max: 2.0}
