# yaml-language-server: $schema=../../docs/campaign.schema.json
# CI regression: the keyed peg's square stage (paper 000, IV-B): vision-guided turn against the blind search.
name: regression_square
description: Keyway alignment from the cameras (morphology) and the blind clockwise search, 6 deflections.
seed: 103
trials: 6                        # each trial renders frames, and the blind search walks up to 45°: about 25 s
scenario: keyed_60mm_square
initial_error:
  position: {kind: fixed}
  deflection: {kind: uniform_deflection, min_deg: 1.0, max_deg: 45.0}   # half the paper's 90°: half the blind walk
  light: {kind: choice, conditions: [normal]}
limits:
  time_budget_s: 150.0           # as campaigns/huang_square.yaml
strategies:
  - square_vision_morphology
  - square_blind

# Written by `pih check --bless`; bless again after a deliberate change rather than editing the bands.
expect:
  blessed:
    run: /tmp/regrun/ref_square
    date: '2026-12-15T06:48:46+00:00'
    trials: 6
    seed: 103
    campaign_hash: 496ce7df320d9f103fb9999541603a2719806733facfbf44998d3420371e75f8
    code: {version: 0.1.0, commit: 4784443337a3e907387004fefea74f84dcf906ba, dirty: true, source_sha256: 53fa6c40362bb1eda9045d12b0a65ee7ff693e7942a750442f1ddd9f11adf3ce}
    versions: {mujoco: 4.0.1, numpy: 2.4.6}
    models: {}
    rows: regression_square.reference.jsonl
    confidence: 0.99
  arms:
    Dual monocular vision (morphology):
      success_rate: [0.3333, 1.0]
      mean_time_s: [0.0, 4.2037]
      invalid_max: 3
      errors_max: 0
    Blind search:
      success_rate: [0.3333, 1.0]
      mean_time_s: [0.0, 37.5234]
      invalid_max: 3
      errors_max: 0
  comparisons:
  - {name: vision faster than the blind search, metric: time_s, a: Dual monocular vision (morphology), relation: <, b: Blind
      search}
