# yaml-language-server: $schema=../../docs/campaign.schema.json
# CI regression (pih check campaigns/regression/): the round peg scene and the Archimedes spiral at two pitches.
# Its expect: block is written by `pih check --bless RUN_DIR`; the comparison below is written by hand.
name: regression_round
description: Archimedes spiral at two pitches on the 60 mm round fit, 30 starts within 0.6 mm.
seed: 101
trials: 30                       # paper 000's 30; about 35 s on 2 cores
scenario: round_60mm
initial_error:
  position: {kind: uniform_disc, radius_mm: 0.6}
limits:
  time_budget_s: 30.0            # a 0.6 mm start takes under 10 s at either pitch
strategies:
  - spiral_60mm
  - from: spiral_60mm
    label: spiral, 0.09 mm pitch
    params: {pitch_mm: 0.09}

# Written by `pih check --bless`; bless again after a deliberate change rather than editing the bands.
expect:
  blessed:
    run: /tmp/regrun/ref_round
    date: '2026-12-15T06:48:17+00:00'
    trials: 30
    seed: 101
    campaign_hash: e695c7fda4d019b4dd22e77e5553e7759b4cd565d1b125257e9cbf09e2fda7ac
    code: {version: 0.1.0, commit: 4784443337a3e907387004fefea74f84dcf906ba, dirty: true, source_sha256: 53fa6c40362bb1eda9045d12b0a65ee7ff693e7942a750442f1ddd9f11adf3ce}
    versions: {mujoco: 4.0.1, numpy: 2.4.6}
    models: {}
    rows: regression_round.reference.jsonl
    confidence: 0.99
  arms:
    Archimedes spiral:
      success_rate: [0.8333, 1.0]
      mean_time_s: [1.8606, 4.7733]
      invalid_max: 4
      errors_max: 0
    spiral, 0.09 mm pitch:
      success_rate: [0.8333, 1.0]
      mean_time_s: [1.7486, 4.4066]
      invalid_max: 4
      errors_max: 0
  comparisons:
  - {name: coarser pitch finds the hole as often, metric: success, a: 'spiral, 0.09 mm pitch', relation: '>=', b: Archimedes
      spiral}
