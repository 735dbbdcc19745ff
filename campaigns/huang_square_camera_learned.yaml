# yaml-language-server: $schema=../docs/campaign.schema.json
# The learned net under each imperfection of huang_square_camera alone (that campaign runs morphology under each,
# and the net only in MuJoCo's frame and through all the documented ones together): a net is tied to the frames it
# learned, so each variant's net is trained on frames rendered through that variant's scenario, key for key
# (configs/training/huang_square_<factor>.yaml). Not part of `pih reproduce 000`: its seven nets take about 45
# minutes to train on 2 cores. Every value is huang_square_camera's, with its source there.
# First: pih train configs/training/huang_square_<factor>.yaml for each factor below (and huang_square.yaml)
name: huang_square_camera_learned
description: >
  The learned-segmentation arm of dual monocular vision from huang_square's 30 starts under its five light
  conditions, in MuJoCo's frame and under each imperfection of huang_square_camera alone, each with a net trained
  through it.
seed: 20240603                   # huang_square's: the same 30 starts and light conditions
trials: 30                       # paper 000, IV-B: 30 sets of experiments
scenario: keyed_60mm_square
initial_error:
  position: {kind: fixed}
  deflection: {kind: uniform_deflection, min_deg: 1.0, max_deg: 90.0}   # huang_square's
  light: {kind: choice, conditions: [normal, low, intense, relatively_strong, relatively_low]}
limits:
  time_budget_s: 150.0           # huang_square's
  max_force_n: 50.0              # paper 000, IV
  max_moment_nm: 5.0             # paper 000, IV
strategies:
  - square_vision_learned
variants:
  - name: ideal                  # huang_square's net, in the frames it was trained on
  - name: sensor noise           # huang_square_camera's, with their sources
    scenario: {sensors: {end_camera: {noise_sigma: 0.0, imaging: &sensor {full_well_e: 10700, read_noise_e: 2.5,
                                                                          shot_noise: true}},
                         bottom_camera: {noise_sigma: 0.0, imaging: *sensor}}}
    params: {segmentation: huang_square_sensor_noise/segnet.eqx}
  - name: gamma 0.45
    scenario: {sensors: {end_camera: {imaging: &gamma {full_well_e: 10700, gamma: 0.45}},
                         bottom_camera: {imaging: *gamma}}}
    params: {segmentation: huang_square_gamma/segnet.eqx}
  - name: vignetting
    scenario: {sensors: {end_camera: {imaging: &vignetting {full_well_e: 10700, vignetting_exponent: 4}},
                         bottom_camera: {imaging: *vignetting}}}
    params: {segmentation: huang_square_vignetting/segnet.eqx}
  - name: defocus f/4
    scenario: {sensors: {end_camera: {imaging: &defocus {full_well_e: 10700, f_number: 4.0, pixel_pitch_um: 42.2}},
                         bottom_camera: {imaging: *defocus}}}
    params: {segmentation: huang_square_defocus/segnet.eqx}
  - name: textures
    scenario: {geometry: {materials: {
      machined_steel: {texture: {kind: turned, period_mm: 0.1, contrast: 0.25, scratches: 12, pixels: 512}},
      shaft_steel: {texture: {kind: turned, period_mm: 0.1, contrast: 0.25, scratches: 6, pixels: 512, seed: 1}},
      ground_steel: {texture: {kind: ground, period_mm: 0.05, contrast: 0.2, scratches: 8, pixels: 512, seed: 2}}}}}
    params: {segmentation: huang_square_textures/segnet.eqx}
  - name: spot lamp
    scenario: {geometry: {lights: [{name: lamp, type: spot, pos_mm: [100, -150, 600], dir: [-0.15, 0.25, -1.0],
                                    exponent: 1.0, attenuation: [0, 0, 2.55]}]}}
    params: {segmentation: huang_square_spot_lamp/segnet.eqx}
  - name: ring light             # not the paper's set-up: a what-if, as in huang_square_camera
    scenario: {geometry: {lights: [{name: lamp, pos_mm: [100, -150, 600], dir: [-0.15, 0.25, -1.0]},
                                   {name: ring_light, type: spot, mount: carriage, room: false,
                                    pos_mm: [70.7, 70.7, 255], dir: [-52.3, -52.3, -200], cutoff_deg: 15,
                                    diffuse: 0.3, specular: 0.3, ambient: 0.0}]}}
    params: {segmentation: huang_square_ring_light/segnet.eqx}
reference:
  source: "Huang et al., IEEE Access (paper 000), Tables 1 and 3 (printed beside every arm)"
  strategies:
    Dual monocular vision (ISSbDL): {success_rate: 0.967, mean_time_s: 10.2, values: {q_corner_error_mm: 0.39}}
  table:                         # Table 1 (text, III-B.1): mean corner error (mm) by light, per detector
    ISSbDL: {values: {normal: 0.33, low: 0.40, intense: 0.41, all: 0.38}}
