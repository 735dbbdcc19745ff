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
    params: {classifier: regression/ga_svm.skops}
  - spiral_60mm

# Written by `pih check --bless`; bless again after a deliberate change rather than editing the bands.
expect:
  blessed:
    run: /tmp/ref-regression_keyed
    date: '2026-12-25T11:56:22+00:00'
    trials: 20
    seed: 102
    campaign_hash: cf65f5b1c7fd982df774df50c2aaf6e19b1a4780192c3d20859feb40eac04928
    code: {version: 0.1.0, commit: 14b3031aeb72460fefed3b5346d60ba7082294f2, dirty: true, source_sha256: e91247a5ac5e3e40d5bb2e1b930d38ad64973f68449d3ae2bafc58439fc86299}
    versions: {mujoco: 4.0.1, numpy: 2.4.6}
    models: {'models:regression/ga_svm.skops': 73e893f1011324305b5f9fd19793171bd478832e1e9754f78f4472acce5bb220}
    rows: regression_keyed.reference.jsonl
    rows_sha256: 904cd09a2f8b1305936660fe53998a51942b24e460cc966042be1a437ffee421
    float_identity:
      blas: scipy-openblas 0.3.31.188.0 Haswell
      cpu: AuthenticAMD family 26 model 2 AMD EPYC
      environment: {OPENBLAS_CORETYPE: Haswell}
      flags: [avx, avx2, avx512_bf16, avx512_bitalg, avx512_vbmi2, avx512_vnni, avx512_vp2intersect, avx512_vpopcntdq, avx512bw,
        avx512cd, avx512dq, avx512f, avx512ifma, avx512vbmi, avx512vl, avx_vnni, bmi2, f16c, fma, sse4_1, sse4_2]
      hash: 06e3a1b49a69caa7
      libc: glibc 2.36
      machine: x86_64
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
