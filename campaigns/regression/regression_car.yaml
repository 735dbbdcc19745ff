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
    run: /tmp/ref-regression_car
    date: '2026-12-25T11:56:07+00:00'
    trials: 20
    seed: 104
    campaign_hash: fdb551ec942f36e5ec5581d6a7710833818fe598726224978aced62c607a6b60
    code: {version: 0.1.0, commit: 14b3031aeb72460fefed3b5346d60ba7082294f2, dirty: false, source_sha256: e91247a5ac5e3e40d5bb2e1b930d38ad64973f68449d3ae2bafc58439fc86299}
    versions: {mujoco: 4.0.1, numpy: 2.4.6}
    models: {}
    rows: regression_car.reference.jsonl
    rows_sha256: 49890b12caa2b478acf9e968bc8126b28b75d74ec0b1a42ec4078c66fa38cb27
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
