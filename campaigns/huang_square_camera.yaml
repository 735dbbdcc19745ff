# yaml-language-server: $schema=../docs/campaign.schema.json
# Does a camera and a part that look real produce paper 000's morphology drop under light (Table 1: identified
# 76.74 %, 0.97 mm; Table 3: 76.7 % success, 0.99 mm)? huang_square's 30 starts and five light conditions, with
# each imperfection of pih.sim.sensors.imaging, pih.sim.materials and pih.sim.lighting alone, then the documented
# ones together. Every value below was fixed, with its source or as a judgement, before this campaign was first run.
# The learned net is tested where it was trained: on MuJoCo's frame (huang_square's net) and through the documented
# camera (a net trained on frames rendered through it, configs/training/huang_square_camera.yaml). A factor alone
# runs morphology only: a net is tied to the frames it learned, and a net per factor is 12 min of training each.
# First: pih train configs/training/huang_square.yaml and configs/training/huang_square_camera.yaml
name: huang_square_camera
description: >
  Dual monocular vision on the keyed shaft from huang_square's 30 starts under its five light conditions, through
  MuJoCo's frame (ideal) and through a lens and sensor model, textured steel and a spot lamp: each alone for
  morphology, all the documented ones together for morphology and for a net trained through them.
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
  - square_vision_morphology
variants:
  - name: ideal                  # huang_square's frames: MuJoCo's render, 3-level white noise
  # ---- one factor at a time, morphology only ------------------------------------------------------------
  # The sensor: a Sony IMX250 (2/3", 3.45 um, the global-shutter CMOS of many industrial cameras): saturation
  # capacity 10.7 ke- (Teledyne DALSA Genie Nano M2450 manual, 8/12-bit standard design), temporal dark noise
  # 2.5 e- (judgement, within the 2-3 e- EMVA 1288 sheets give Pregius pixels). Taken per image pixel, as if
  # the 200 x 150 frame were the sensor's own pixels: a frame resized from the 5 MP sensor would average 150
  # pixels into each and be quieter still. Replaces the ideal world's judged 3-level white noise.
  - name: sensor noise
    strategies: [Dual monocular vision (morphology)]
    scenario: {sensors: {end_camera: {noise_sigma: 0.0, imaging: &sensor {full_well_e: 10700, read_noise_e: 2.5,
                                                                          shot_noise: true}},
                         bottom_camera: {noise_sigma: 0.0, imaging: *sensor}}}
  # An 8-bit encoding gamma: a machine-vision camera's default is 1 (linear, what the ideal world has); 0.45 is
  # the display gamma a camera set up for viewing would use (judgement: the value a user would switch to)
  - name: gamma 0.45
    strategies: [Dual monocular vision (morphology)]
    scenario: {sensors: {end_camera: {imaging: &gamma {full_well_e: 10700, gamma: 0.45}},
                         bottom_camera: {imaging: *gamma}}}
  # Vignetting: an ideal thin lens's natural cos^4 fall-off (physics; a real lens adds its own): 0.92 of the
  # centre's light in the end camera's corners (11.9 deg off the axis), 0.80 in the bottom camera's
  - name: vignetting
    strategies: [Dual monocular vision (morphology)]
    scenario: {sensors: {end_camera: {imaging: &vignetting {full_well_e: 10700, vignetting_exponent: 4}},
                         bottom_camera: {imaging: *vignetting}}}
  # Defocus: each camera focused at its look-at point, f/4 (judgement: a C-mount lens stopped down two stops from
  # f/2). The image pixel is 3.45 um x 2448 / 200 = 42.2 um of the IMX250 (its 5 MP frame resized to 200 px
  # across), so the fields of view give 25.0 mm (end) and 16.3 mm (bottom) lenses, the 25 and near the 16 mm
  # stock focal lengths. The gear face 50 mm below the key's top blurs over about 4 px in the end camera (213 mm
  # away); the light is integrated before the sensor clips, so a blurred highlight blooms
  - name: defocus f/4
    strategies: [Dual monocular vision (morphology)]
    scenario: {sensors: {end_camera: {imaging: &defocus {full_well_e: 10700, f_number: 4.0, pixel_pitch_um: 42.2}},
                         bottom_camera: {imaging: *defocus}}}
  # Machined steel: the gear face and the shaft turned (finish-turning feed 0.1 mm a revolution, within the
  # 0.05-0.2 mm of finish turning), the key ground (streaks 0.05 mm apart); marks swinging a quarter of the
  # brightness and a dozen scratches per 20 mm (judgements: no measured texture of these parts is published)
  - name: textures
    strategies: [Dual monocular vision (morphology)]
    scenario: {geometry: {materials: &steel {
      machined_steel: {texture: {kind: turned, period_mm: 0.1, contrast: 0.25, scratches: 12, pixels: 512}},
      shaft_steel: {texture: {kind: turned, period_mm: 0.1, contrast: 0.25, scratches: 6, pixels: 512, seed: 1}},
      ground_steel: {texture: {kind: ground, period_mm: 0.05, contrast: 0.2, scratches: 8, pixels: 512, seed: 2}}}}}
  # The room lamp as a lamp, not the sun: a spot 0.63 m from the work with the inverse-square fall-off (physics;
  # a2 = 1 / 0.626^2 keeps its level at the gear as the directional lamp's), a broad beam (exponent 1, cutoff
  # 45 deg: judgement). MuJoCo's point light ignores its levels (pih.sim.lighting), so a spot stands for a lamp
  - name: spot lamp
    strategies: [Dual monocular vision (morphology)]
    scenario: {geometry: {lights: &lamp [{name: lamp, type: spot, pos_mm: [100, -150, 600],
                                          dir: [-0.15, 0.25, -1.0], exponent: 1.0, attenuation: [0, 0, 2.55]}]}}
  # Not the paper's set-up (it names no light of its own): a ring light on the end camera that the room's
  # conditions do not dim, as machine-vision cells often add; a what-if, left out of "documented camera"
  - name: ring light
    strategies: [Dual monocular vision (morphology)]
    scenario: {geometry: {lights: [{name: lamp, pos_mm: [100, -150, 600], dir: [-0.15, 0.25, -1.0]},
                                   {name: ring_light, type: spot, mount: carriage, room: false,
                                    pos_mm: [70.7, 70.7, 255], dir: [-52.3, -52.3, -200], cutoff_deg: 15,
                                    diffuse: 0.3, specular: 0.3, ambient: 0.0}]}}
  # ---- the documented ones together: sensor noise, vignetting, defocus, textures, the spot lamp (gamma stays
  # at the camera's default of 1) --------------------------------------------------------------------------
  - name: documented camera
    strategies: [Dual monocular vision (morphology)]
    scenario: &documented
      sensors:
        end_camera: {noise_sigma: 0.0, imaging: &camera {full_well_e: 10700, read_noise_e: 2.5, shot_noise: true,
                                                         vignetting_exponent: 4, f_number: 4.0, pixel_pitch_um: 42.2}}
        bottom_camera: {noise_sigma: 0.0, imaging: *camera}
      geometry: {materials: *steel, lights: *lamp}
  - name: documented camera, net trained through it
    strategies: [Dual monocular vision (ISSbDL)]
    scenario: *documented
    params: {segmentation: huang_square_camera/segnet.eqx}   # pih train configs/training/huang_square_camera.yaml
  # ---- the paper's "no corner found under low and intense light" (Table 1): every start under one light, for
  # morphology, in MuJoCo's frame and through the documented camera (a uniform draw puts 6 of 30 under each)
  - {name: "ideal, low light", strategies: [Dual monocular vision (morphology)],
     initial_error: {light: {conditions: [low]}}}
  - {name: "ideal, intense light", strategies: [Dual monocular vision (morphology)],
     initial_error: {light: {conditions: [intense]}}}
  - {name: "documented camera, low light", strategies: [Dual monocular vision (morphology)], scenario: *documented,
     initial_error: {light: {conditions: [low]}}}
  - {name: "documented camera, intense light", strategies: [Dual monocular vision (morphology)], scenario: *documented,
     initial_error: {light: {conditions: [intense]}}}
reference:
  source: "Huang et al., IEEE Access (paper 000), Tables 1 and 3 (printed beside every arm)"
  strategies:
    Dual monocular vision (ISSbDL): {success_rate: 0.967, mean_time_s: 10.2, values: {q_corner_error_mm: 0.39}}
    Dual monocular vision (morphology): {success_rate: 0.767, mean_time_s: 17.8,
                                         values: {q_corner_error_mm: 0.99, identification_rate: 0.7674}}
  table:                         # Table 1 (text, III-B.1): mean corner error (mm) by light, per detector
    ISSbDL: {values: {normal: 0.33, low: 0.40, intense: 0.41, all: 0.38}}
    Morphology: {values: {all: 0.97, identification_rate: 0.7674}, note: "no corner found under low and intense light"}
