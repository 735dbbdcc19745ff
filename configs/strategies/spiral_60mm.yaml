# Archimedes spiral for the 60 mm / 60.1 mm fit. Paper 000 does not give its spiral's parameters;
# these follow from the geometry (radial clearance c = 0.05 mm), not from the paper's times.
name: spiral
label: Archimedes spiral
params:
  pitch_mm: 0.08       # below the capture width 2c = 0.1 mm: every point of the disc is passed within 0.04 mm
  speed_mm_s: 2.0      # a pass within 0.04 mm of the axis stays within c for >= 30 ms; the peg sinks past
                       # the edge in ~5 ms at 10 N over 1000 N·s/m, so it is caught, not skipped over
  press_n: 10.0        # paper 000, IV-B: the press force its F_z traces show (10 N)
  max_radius_mm: 1.0   # covers the 0.6 mm error disc with margin
  drop_mm: 0.2         # hole detected by the axial drop: far above µm contact noise, well under the depth
  insert_timeout_s: 2.0
