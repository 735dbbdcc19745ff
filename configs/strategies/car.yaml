# Contact and Rotation with orientation correction, as run in paper 001, III-C.
name: car
label: CaR
params:
  press_n: 10.0            # paper 001, III-C: contact force f_z = 10 N
  free_band_n: 1.0         # paper 001, III-C: inserted when the axial reading is within 1 N of f_free
  free_window_s: 0.05      # not stated: f_free averaged over 5 samples of the 10 ms sensor, in free space, after
                           # the errors are applied (III-C) and again after each correction's tilt
  spin_speed_deg_s: 180.0  # not stated: half a turn a second keeps the rotational force f_r (eq. 3) below
                           # the static friction at 10 N, so the peg walks about its contact (eq. 6)
  spin_turn_deg: 60.0      # not stated: counterclockwise 60°, then clockwise 120° (back through the start to 60°
                           # the other way). Pivoting about a contact on the hole edge (radius 8.05 mm) brings
                           # the peg axis onto the hole axis after 2·asin(d/16 mm): 42° from the ±4 mm square's
                           # corner; the palm turns ~1/0.75 of that because the joint's torsion (3.41 N·m/rad)
                           # takes up the rest. A full turn only walked the peg away (issue 4 note).
  estimate_after_s: 0.1    # paper 001, III-C: moments at contact and 0.1 s after rotation starts
  sensor_to_joint_mm: 95.7 # paper 001, II-A: the sensor's force and torque are converted to the flexible joint
  correction_deg: 3.0      # paper 001, III-C
  max_corrections: 2       # paper 001, III-C: three CaR attempts at most
  retract_mm: 2.0          # not stated: clears the 0.7 mm drop of a 5° rim and the joint's sag
  retract_force_n: 5.0     # not stated: a gentle pull-back
  tilt_time_s: 0.3         # not stated: robot reorientation time for a few degrees
  drop_mm: 0.5             # not stated: the gripper's own height (III-C) must have gone 0.5 mm below where it
                           # pressed, at the same press: in, not slipped aside (a 5° rim drops 0.7 mm)
  insert_timeout_s: 2.0
  settle_timeout_s: 1.0    # the press axis' damper loads the joint (7.15 N/mm) with a 0.14 s time constant
