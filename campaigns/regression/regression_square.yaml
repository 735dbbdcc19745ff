# yaml-language-server: $schema=../../docs/campaign.schema.json
# CI regression: the keyed peg's square stage (paper 000, IV-B): vision-guided turn against the blind search.
name: regression_square
description: Keyway alignment from the cameras (morphology) and the blind clockwise search, 10 deflections.
seed: 103
trials: 10                       # each trial renders frames, and the blind search walks up to 45°: about 30 s.
                                 # 6 left only 3 paired successes (3 of 6 vision trials failed on the
                                 # key-corner camera), too few for the comparison below at alpha = 0.05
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
    run: /tmp/ref-regression_square
    date: '2026-12-25T11:57:15+00:00'
    trials: 10
    seed: 103
    campaign_hash: 1c6b6425e52c7b0ef46147929a3fddc3d8eaf9a483f2d071d1ab8cb863b650d0
    code: {version: 0.1.0, commit: 14b3031aeb72460fefed3b5346d60ba7082294f2, dirty: true, source_sha256: e91247a5ac5e3e40d5bb2e1b930d38ad64973f68449d3ae2bafc58439fc86299}
    versions: {mujoco: 4.0.1, numpy: 2.4.6}
    models: {}
    rows: regression_square.reference.jsonl
    rows_sha256: 4fca6aef6ca0222d16e5f3fc1264c55f303106325c8c69bfacb7e389b0efbe8f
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
    Dual monocular vision (morphology):
      success_rate: [0.1, 1.0]
      mean_time_s: [0.6504, 4.2409]
      invalid_max: 6
      errors_max: 0
    Blind search:
      success_rate: [0.6, 1.0]
      mean_time_s: [0.0, 32.358]
      invalid_max: 4
      errors_max: 0
  comparisons:
  - {name: vision faster than the blind search, metric: time_s, a: Dual monocular vision (morphology), relation: <, b: Blind
      search}
