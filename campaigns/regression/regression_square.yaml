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
    run: /tmp/ref-regression_square
    date: '2026-12-25T11:16:27+00:00'
    trials: 6
    seed: 103
    campaign_hash: 767eaf821f73c4b12ee5be2842d1f43ac8d491d37462c42dd57e6443079d8261
    code: {version: 0.1.0, commit: ddc241a9608f04cfd074bc78dc906d917bf958f6, dirty: true, source_sha256: 18b7d5d1f3f546730a689015f1be763c5a92e9f0127dfc033e198c73e5490cac}
    versions: {mujoco: 4.0.1, numpy: 2.4.6}
    models: {}
    rows: regression_square.reference.jsonl
    rows_sha256: aaebe17bb277c0324a84bf23b60826944faa3b0a293f935c14a0d5a16f61fbb3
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
      success_rate: [0.0, 1.0]
      mean_time_s: [0.0, 9.8863]
      invalid_max: 5
      errors_max: 0
    Blind search:
      success_rate: [0.3333, 1.0]
      mean_time_s: [0.0, 37.144]
      invalid_max: 3
      errors_max: 0
  comparisons:
  - {name: vision faster than the blind search, metric: time_s, a: Dual monocular vision (morphology), relation: <, b: Blind
      search}
