# The keyed-peg paper's square hole-finding stage (paper 000, II-B, III-B and IV-B): the 60 mm shaft is in the
# gear bore, its flat key rests on the gear face turned off the keyway, and the robot's sixth joint turns it in.
name: keyed_60mm_square
scene: keyed_peg_square
description: 60 mm keyed shaft in a 60.1 mm bore; 18 mm key over an 18.05 mm keyway; end and bottom cameras.
physics: default
geometry:
  peg_diameter_mm: 60.0          # paper 000, II-A
  hole_diameter_mm: 60.1         # paper 000, II-A: 0.1 mm fit tolerance
  peg_length_mm: 100.0           # as keyed_60mm: the shaft stub, flange 100 mm above the tip
  peg_density_kg_m3: 7850        # steel
  plate_thickness_mm: 20.0       # as keyed_60mm: the gear hub
  ring_width_mm: 10.0            # as keyed_60mm
  polygon_error_um: 10.0         # as keyed_60mm
  friction: 0.3                  # as keyed_60mm: steel on machined steel with light oil
  insertion_depth_mm: 2.0        # as keyed_60mm (the circular stage's depth; not used by this stage)
  key_insertion_depth_mm: 2.0    # not stated: success is the key 2 mm into the keyway, 40x its 0.05 mm fit,
                                 # as the circular stage counts the peg in at 2 mm
  key_length_mm: 50.0            # paper 000, II-A
  key_width_mm: 18.0             # paper 000, II-A
  key_height_mm: 11.0            # paper 000, II-A
  key_protrusion_mm: 4.0         # as keyed_60mm: DIN 6885 seats an 18x11 key 7 mm into the shaft
  key_bottom_mm: 5.0             # as keyed_60mm: the key starts 5 mm above the tip, so the tip is 5 mm into
                                 # the bore when the key rests on the gear face
  key_azimuth_deg: 0.0           # the sixth joint's zero registers key and keyway
  keyway_width_mm: 18.05         # paper 000, II-A: 0.05 mm circumferential tolerance to the key
  keyway_depth_mm: 4.4           # as keyed_60mm: DIN 6885 hub keyway depth t2
  gear_outer_diameter_mm: 160.0  # not stated: only what the cameras see beyond the modelled face
  lighting:                      # not stated: MuJoCo light levels (directional lamp above, no headlight) and the
                                 # room light seen through a gap (emission of the backlight). Normal exposes the
                                 # ground key at about 3/4 of full scale; each step down or up scales the lamp
                                 # by about 1.7x; intense light saturates the steel's highlights, low light
                                 # leaves the key within a few noise sigmas of the gear face
    normal:            {diffuse: 0.55, specular: 0.3, ambient: 0.15, backlight: 0.8}
    relatively_low:    {diffuse: 0.32, specular: 0.18, ambient: 0.09, backlight: 0.5}
    low:               {diffuse: 0.18, specular: 0.1, ambient: 0.05, backlight: 0.3}
    relatively_strong: {diffuse: 0.95, specular: 0.5, ambient: 0.25, backlight: 1.0}
    intense:           {diffuse: 1.6, specular: 0.9, ambient: 0.4, backlight: 1.0}
robot:                           # what holds the peg (pih.robots)
  kind: carriage
  servo_stiffness_n_per_m: 1.0e+5 # as keyed_60mm
  servo_damping_ratio: 1.0
  axial_damping_n_s_per_m: 1000  # free approach speed = force / damping
  approach_gap_mm: 0.5           # the key starts 0.5 mm above the gear face
  touch_force_n: 2.0
  press_ramp_s: 0.1
sensors:                         # name -> kind and its keys (pih.sensors)
  wrist:                         # the F/T sensor at the wrist
    kind: wrench
    sample_period_s: 0.001       # 1 kHz F/T stream
    noise_force_n: 0.0682        # paper 000, III-A.1: ATI Omega160 accuracy, as 1 sigma
    noise_moment_nm: 0.0076      # paper 000, III-A.1
    lowpass_hz: 50.0             # as keyed_60mm
    tare_s: 0.05
  end_camera:                    # paper 000, II-B: "an end camera" on the robot, to find the key's corner Q
    kind: camera
    mount: carriage              # the robot's end before its sixth joint (the tip's mount): it does not turn
                                 # with the shaft, so the key moves across its image as the shaft turns
    pos_mm: [70.7, 70.7, 255.0]  # not stated: on a bracket 100 mm out along the bisector of the key's 1-90 deg
                                 # arc, 200 mm above the key's top (155 mm above the flange), clear of the shaft
    look_at_mm: [18.4, 18.4, 55.0] # the arc's middle in the key's top plane, 5 + 50 mm above the tip
    up: [-1.0, -1.0, 0.0]        # image up = toward the axis: the arc runs across the image
    fovy_deg: 14.44              # not stated: a 25 mm lens on the image's 42.2 um pixels (a 3.45 um IMX250
                                 # pixel x 2448/200): 2 atan(75 x 0.0422 / 25); 74 x 56 mm at the key's top,
                                 # 0.37 mm per pixel, the whole arc with the key's 18 mm width on either end
    width: 200                   # paper 000, III-B.1: images of [200, 150, 3]
    height: 150
    noise_sigma: 3.0             # not stated: 3 of 255 levels, an industrial CMOS camera's read noise
    exposure_s: 0.033            # not stated: one frame of a 30 fps camera
  bottom_camera:                 # paper 000, II-B: under the table, looks up through the through-hole at the
    kind: camera                 # keyway corner P and the bright gap between key and keyway
    mount: table                 # the gear's underside on the axis, 20 mm below its face
    pos_mm: [32.2, 0.0, -40.0]   # not stated: 60 mm below the gear face, under the keyway's middle
    look_at_mm: [32.2, 0.0, 20.0] # the gear face above the keyway
    up: [1.0, 0.0, 0.0]
    fovy_deg: 22.0               # not stated: 23 x 31 mm at the gear face (0.16 mm per pixel): the whole
                                 # 18 mm keyway with margin
    width: 200
    height: 150
    noise_sigma: 3.0
    exposure_s: 0.033
validity:
  max_penetration_fraction: 0.2  # of the tightest fit: the key's 25 µm side clearance (5 µm)
