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
    run: /tmp/ref-regression_round
    date: '2026-12-25T11:56:50+00:00'
    trials: 30
    seed: 101
    campaign_hash: e695c7fda4d019b4dd22e77e5553e7759b4cd565d1b125257e9cbf09e2fda7ac
    code: {version: 0.1.0, commit: 14b3031aeb72460fefed3b5346d60ba7082294f2, dirty: true, source_sha256: e91247a5ac5e3e40d5bb2e1b930d38ad64973f68449d3ae2bafc58439fc86299}
    versions: {mujoco: 4.0.1, numpy: 2.4.6}
    models: {}
    rows: regression_round.reference.jsonl
    rows_sha256: 0a2b92c9e8596e20e7282b242a60bc33a3013e977e0880b13d72ee7a9b5bad90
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
