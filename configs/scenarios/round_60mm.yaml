# The keyed-peg paper's circular stage without the key (paper 000, section II-A):
# a 60 mm peg into a 60.1 mm hole (0.1 mm fit, 0.05 mm radial clearance).
name: round_60mm
scene: round_peg
description: 60 mm round peg, 60.1 mm round through-hole, no chamfer, no key.
physics: default
geometry:
  peg_diameter_mm: 60.0          # paper 000, II-A
  hole_diameter_mm: 60.1         # paper 000, II-A: 0.1 mm fit tolerance
  peg_length_mm: 100.0           # not stated: a typical shaft stub; sets the wrist lever arm (0.1 m)
  peg_density_kg_m3: 7850        # steel
  plate_thickness_mm: 20.0       # not stated: a gear hub; deeper than any insertion depth used
  ring_width_mm: 10.0            # plate modelled 10 mm around the hole: wider than any start offset
  polygon_error_um: 10.0         # hole polygon within 10 µm of the circle: 1/5 of the radial clearance
  friction: 0.3                  # not stated: steel on machined steel with light oil, between 0.15 and 0.5
  insertion_depth_mm: 2.0        # not stated: 40x the clearance, unambiguous for "the peg is in"
robot:                           # what holds the peg (pih.robots)
  kind: carriage
  servo_stiffness_n_per_m: 1.0e+5 # an industrial arm's tool-point stiffness is 1e5-1e6 N/m
  servo_damping_ratio: 1.0       # critically damped in the plane
  axial_damping_n_s_per_m: 1000  # free approach speed = force / damping: 10 mm/s at 10 N, 2 mm/s at touch
  approach_gap_mm: 0.5           # start 0.5 mm above the surface
  touch_force_n: 2.0             # gentle first contact; a dropped peg kicked 30 N in the measurements
  press_ramp_s: 0.1              # then ramp to the strategy's press force
  move_speed_mm_s: 2.0           # not stated: one speed for every move in the plane; a spiral pass within 0.04 mm of
                                 # the axis stays within c for >= 30 ms, while the peg sinks past the edge in ~5 ms
                                 # at 10 N over 1000 N·s/m: caught, not skipped over
  settle_s: 0.1                  # not stated: the dwell wherever a strategy stops to read the wrist: 5x the 20 ms
                                 # settling time of the 1e5 N/m servo, then ...
  measure_window_s: 0.05         # ... 50 samples at 1 kHz averaged (the white noise ~3x down)
sensors:                         # name -> kind and its keys (pih.sensors)
  wrist:                         # the F/T sensor at the wrist
    kind: wrench
    sample_period_s: 0.001       # 1 kHz F/T stream, the control rate
    noise_force_n: 0.0682        # paper 000, III-A.1: ATI Omega160 accuracy, used as 1 sigma
    noise_moment_nm: 0.0076      # paper 000, III-A.1
    lowpass_hz: 50.0             # not stated: keeps the 20 ms reaction a safety stop needs, cuts noise 2.5x
    tare_s: 0.05                 # the sensor is zeroed on 50 samples with the peg hanging free
    tare_bias_force_n: 0.0682    # paper 000, III-A.1: ΔF is an accuracy, not only noise: the zero each tare takes is
                                 # off by up to ±ΔF per axis (hysteresis, drift), uniform within it (GUM type B)
    tare_bias_moment_nm: 0.0076  # paper 000, III-A.1: likewise within ±ΔM
validity:
  max_penetration_fraction: 0.2  # a trial penetrating more than 10 µm (0.2 x 50 µm) is invalid
