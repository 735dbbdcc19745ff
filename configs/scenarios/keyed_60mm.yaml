# The keyed-peg paper's gearbox output shaft and gear, circular hole-finding stage (paper 000, II-A and IV).
name: keyed_60mm
scene: keyed_peg
description: 60 mm peg with a 50x18x11 mm flat key, 60.1 mm gear bore with an 18.05 mm keyway.
physics: default
geometry:
  peg_diameter_mm: 60.0          # paper 000, II-A
  hole_diameter_mm: 60.1         # paper 000, II-A: 0.1 mm fit tolerance
  peg_length_mm: 100.0           # not stated: shaft stub length; sets the wrist lever arm (0.1 m)
  peg_density_kg_m3: 7850        # steel
  plate_thickness_mm: 20.0       # not stated: gear hub; deeper than the insertion depth
  ring_width_mm: 10.0            # gear face modelled 10 mm around the bore: wider than any start offset
  polygon_error_um: 10.0         # bore polygon within 10 µm of the circle (1/5 of the radial clearance)
  friction: 0.3                  # not stated: steel on machined steel with light oil
  insertion_depth_mm: 2.0        # circular stage done: the peg is 2 mm into the bore (40x the clearance)
  key_length_mm: 50.0            # paper 000, II-A (its conclusion says 52; 50 is the body text's figure)
  key_width_mm: 18.0             # paper 000, II-A
  key_height_mm: 11.0            # paper 000, II-A
  key_protrusion_mm: 4.0         # not stated: DIN 6885 seats an 18x11 key 7 mm into a 58-65 mm shaft
  key_bottom_mm: 5.0             # not stated: the key starts 5 mm above the peg tip, clear of the gear
                                 # face through the 2 mm circular stage
  key_azimuth_deg: 90.0          # not stated: the key sits a quarter turn from the keyway (the square
                                 # stage, not this one, turns it in)
  keyway_width_mm: 18.05         # paper 000, II-A: 0.05 mm circumferential tolerance to the key
  keyway_depth_mm: 4.4           # not stated: DIN 6885 hub keyway depth t2 for an 18x11 key
robot:                           # what holds the peg (pih.robots)
  kind: carriage
  servo_stiffness_n_per_m: 1.0e+5 # an industrial arm's tool-point stiffness is 1e5-1e6 N/m
  servo_damping_ratio: 1.0
  axial_damping_n_s_per_m: 1000  # free approach speed = force / damping
  approach_gap_mm: 0.5
  touch_force_n: 2.0
  press_ramp_s: 0.1
  move_speed_mm_s: 2.0           # not stated: one speed for every move of either strategy (spiral, position vector);
                                 # a spiral pass within 0.04 mm of the axis stays within c for >= 30 ms, while the
                                 # peg sinks past the edge in ~5 ms at 10 N over 1000 N·s/m: caught, not skipped
  settle_s: 0.1                  # not stated: the dwell wherever a strategy stops to read the wrist: 5x the 20 ms
                                 # settling time of the 1e5 N/m servo, then ...
  measure_window_s: 0.05         # ... 50 samples at 1 kHz averaged (the white noise ~3x down)
sensors:                         # name -> kind and its keys (pih.sensors)
  wrist:                         # the F/T sensor at the wrist
    kind: wrench
    sample_period_s: 0.001       # 1 kHz F/T stream
    noise_force_n: 0.0682        # paper 000, III-A.1: ATI Omega160 accuracy, as 1 sigma
    noise_moment_nm: 0.0076      # paper 000, III-A.1
    lowpass_hz: 50.0             # not stated: as in round_60mm
    tare_s: 0.05
    tare_bias_force_n: 0.0682    # paper 000, III-A.1: ΔF is an accuracy, not only noise: the zero each tare takes is
                                 # off by up to ±ΔF per axis (hysteresis, drift), uniform within it (GUM type B)
    tare_bias_moment_nm: 0.0076  # paper 000, III-A.1: likewise within ±ΔM; campaigns/huang_sensor_bias.yaml sweeps it
validity:
  max_penetration_fraction: 0.2
