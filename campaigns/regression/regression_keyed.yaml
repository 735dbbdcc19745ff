# yaml-language-server: $schema=../../docs/campaign.schema.json
# CI regression: the keyed peg's circular stage (paper 000, IV-A): position vector against the spiral.
# First: pih train configs/training/regression.yaml   (a small classifier; .ci/run trains it)
name: regression_keyed
description: Position vector (small GA-tuned SVM) and the Archimedes spiral on the 60 mm keyed peg, 20 starts.
seed: 102
trials: 20                       # about 25 s on 2 cores
scenario: keyed_60mm
initial_error:
  position: {kind: uniform_disc, radius_mm: 0.6}   # paper 000, III-A.2
limits:
  time_budget_s: 30.0            # as campaigns/huang_circular.yaml
strategies:
  - from: pv_ga_svm
    params: {classifier: regression/ga_svm.joblib}
  - spiral_60mm

# Written by `pih check --bless`; bless again after a deliberate change rather than editing the bands.
expect:
  blessed:
    run: /tmp/regrun/ref_keyed
    date: '2026-12-15T06:48:29+00:00'
    trials: 20
    seed: 102
    campaign_hash: 2907c9f2b2ca01fbe11ca3169d5eccc8ba48825b738fc5f0936b7d6a3b1bf1da
    code: {version: 0.1.0, commit: 4784443337a3e907387004fefea74f84dcf906ba, dirty: true, source_sha256: 53fa6c40362bb1eda9045d12b0a65ee7ff693e7942a750442f1ddd9f11adf3ce}
    versions: {mujoco: 4.0.1, numpy: 2.4.6}
    models: {'models:regression/ga_svm.joblib': 88705dbba268d29c3602034eeea2f9b9ded35fcdcdc88f74a495bfe28ff162e1}
    rows: regression_keyed.reference.jsonl
    confidence: 0.99
  arms:
    Position vector (GA-SVM):
      success_rate: [0.75, 1.0]
      mean_time_s: [0.9191, 1.4346]
      accuracy_min: 0.7179
      invalid_max: 4
      errors_max: 0
    Archimedes spiral:
      success_rate: [0.75, 1.0]
      mean_time_s: [2.1101, 5.7591]
      invalid_max: 4
      errors_max: 0
  comparisons:
  - {name: position vector faster than the spiral, metric: time_s, a: Position vector (GA-SVM), relation: <, b: Archimedes
      spiral}
