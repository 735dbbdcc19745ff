# yaml-language-server: $schema=../../docs/campaign.schema.json
# CI regression: the dual-arm layered peg-in-hole (paper 002): uni- against bi-spiral P-phase.
name: regression_layered
description: Uni- and bi-spiral P-phase of the 200 mm layered peg, 8 starts uniform 0-5 mm from the ring's axis.
seed: 105
trials: 8                        # two torque-controlled arms at 1 kHz: about 20 s on 2 cores
scenario:
  from: layered_coil
  geometry: {stage: p_phase}
initial_error:
  position: {kind: uniform_distance, max_mm: 5.0}   # paper 002, V-C
limits:
  time_budget_s: 30.0            # as campaigns/layered_p_phase.yaml
  max_force_n: 100.0
  max_moment_nm: 30.0
strategies:
  - from: layered
    label: uni
    params: {p_motion: uni, d_mode: none}
  - from: layered
    label: bi
    params: {p_motion: bi, d_mode: none}

# Written by `pih check --bless`; bless again after a deliberate change rather than editing the bands.
expect:
  blessed:
    run: /tmp/ref-regression_layered
    date: '2026-12-25T11:56:34+00:00'
    trials: 8
    seed: 105
    campaign_hash: 0ec606b7988e7f622acb5234c460f0c7ccf0a71e35346a5c1f55cf5e306bcdd1
    code: {version: 0.1.0, commit: 14b3031aeb72460fefed3b5346d60ba7082294f2, dirty: true, source_sha256: e91247a5ac5e3e40d5bb2e1b930d38ad64973f68449d3ae2bafc58439fc86299}
    versions: {mujoco: 4.0.1, numpy: 2.4.6}
    models: {}
    rows: regression_layered.reference.jsonl
    rows_sha256: 7ef8c0bd77cfa1504295977f7e91f27abf8ce1c06d65594d1e3c35a757ca5038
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
    uni:
      success_rate: [0.5, 1.0]
      mean_time_s: [3.7029, 6.7078]
      invalid_max: 4
      errors_max: 0
    bi:
      success_rate: [0.5, 1.0]
      mean_time_s: [3.6413, 6.7505]
      invalid_max: 4
      errors_max: 0
  comparisons:
  - {name: bi-spiral uses less joint power, metric: joint_power_total_w, a: bi, relation: <, b: uni}
