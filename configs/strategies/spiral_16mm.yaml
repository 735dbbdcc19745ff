# Archimedes spiral for the CaR paper's 16 mm / 16.1 mm fit, on the flexible-joint gripper: a baseline paper 001
# did not run. Same reasoning as spiral_60mm (radial clearance 0.05 mm); the error square is ±4 mm.
name: spiral
label: Archimedes spiral
params:
  pitch_mm: 0.08       # below the capture width 2c = 0.1 mm
  speed_mm_s: 5.0      # faster than spiral_60mm's 2 mm/s so the 60 s budget covers a 2.8 mm radius
  press_n: 10.0        # the CaR press (paper 001, III-C)
  max_radius_mm: 5.7   # the corner of the ±4 mm square (a start drawn at the top puts the tip up to 4.4 mm
                       # further out, beyond what the 60 s budget covers anyway)
  drop_mm: 0.5         # as CaR's drop_mm: in, not slipped aside
  insert_timeout_s: 2.0
