# Algorithm 1 of paper 002 (IV, V-B): bi-spiral P-phase, then async D-phase. Campaigns pick the phases.
name: layered_search
label: layered
params:
  p_motion: bi               # paper 002, Algorithm 1: bi-spiral in the P-phase
  d_mode: async              # paper 002, Algorithm 1: async-mode in the D-phase
  p_pitch_mm: 1.0            # paper 002, V-C: p = 1 mm
  p_speed_mm_s: 10.0         # paper 002, V-C: v = 10 mm/s
  d_pitch_mm: 1.0            # paper 002, V-D: p = 1.0 mm
  d_speed_mm_s: 8.0          # paper 002, V-D: v = 8.0 mm/s
  max_radius_mm: 7.0         # not stated: past the 5 mm error (V-C) plus the 1 mm clearance; 15 s at 10 mm/s
  press_n: 5.0               # not stated: keeps the peg on the face; its sliding friction (0.3 x 5 = 1.5 N) stays
                             # far under the detection threshold
  fall_through_mm: 5.0       # not stated: the approach gap (2 mm) and the ring's 3 mm: a peg that travels this far
                             # without touching went straight through (its start was within the clearance)
  detect_force_n: 8.0        # not stated: a rim riding on the bore's rounded edge is pushed sideways by press x tan θ,
                             # which passes 8 N only beyond θ = 58°, where the rim is over the edge's crown and
                             # falling in; 5x the sliding friction. A peg in the bore is pushed against its wall
                             # through both arms in series (about 2 kN/m): 8 N is 4 mm of the spiral past the wall
  insert_force_n: 10.0       # not stated: twice the press; the free speed is 10 N / 1000 N·s/m = 10 mm/s
  insert_duration_s: 1.5     # not stated: 15 mm of free travel at 10 mm/s, past the ring (5 mm) and the coil's
                             # 10 mm insertion depth...
  insert_depth_mm: 15.0      # ...but the push stops once the tip is 15 mm below the coil's taught face: a peg that
                             # sank before its detection would otherwise go on to where its top leaves the ring
                             # (25 mm with the ring held 5 mm up)
  split_weight_j_m: 1.0e-9   # not stated: lambda of eq. 5. At the uni-spiral's 1 mm and 10 mm/s with 4-5 kg
                             # effective masses, the kinetic terms are ~2e-4 J and the 1/p terms ~4e-6 J (2 %):
                             # the split follows the masses, and no arm's pitch can go to zero
