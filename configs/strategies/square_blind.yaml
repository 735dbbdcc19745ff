# Blind circumferential search (paper 000, IV-B, Table 3's baseline): 0.04 mm clockwise steps, pressing and
# checking the axial force after each, from where the key rests until it drops.
name: blind_circumferential
label: Blind search
params:
  press_n: 10.0                  # as the vision strategy
  step_mm: 0.04                  # paper 000, III-B.2
  arc_radius_mm: 35.2            # as the vision strategy: the key's outer corner
  step_time_s: 0.01              # as the vision strategy
  dwell_s: 0.04                  # as the vision strategy: settle and filter, from the physics
  completion_force_n: 0.10       # paper 000, IV
  completion_moment_nm: 0.01
  drop_mm: 0.2                   # or the peg 0.2 mm lower than where the key met the face: far above the µm
                                 # of contact, reached 20 ms after the key finds the keyway (10 N over 1000 N·s/m)
  max_steps: 3000                # 120 mm of arc: more than the 90 deg start needs
