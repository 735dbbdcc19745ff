# Archimedes spiral for the 60 mm / 60.1 mm fit. Paper 000 does not give its spiral's parameters;
# these follow from the geometry (radial clearance c = 0.05 mm), not from the paper's times. It moves at the
# robot's move speed (the scenario's robot.move_speed_mm_s, 2 mm/s), as the position vector does.
name: spiral
label: Archimedes spiral
params:
  pitch_mm: 0.08       # below the capture width 2c = 0.1 mm: every point of the disc is passed within 0.04 mm
  press_n: 10.0        # paper 000, IV-B: the press force its F_z traces show (10 N)
  max_radius_mm: 1.0   # covers the 0.6 mm error disc with margin
  drop_mm: 0.2         # hole detected by the axial drop: far above µm contact noise, well under the depth
  insert_timeout_s: 2.0
