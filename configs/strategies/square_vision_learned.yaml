# Dual monocular vision with the learned segmentation (paper 000, III-B.2, Fig. 7, Table 3 "ISSbDL").
name: keyway_vision
label: Dual monocular vision (ISSbDL)
params:
  detector: learned
  segmentation: huang_square/segnet.eqx  # in the models folder; written by: pih train configs/training/huang_square.yaml
  press_n: 10.0                  # paper 000, IV-B: F_z "drops sharply from 10 N" when the key goes in
  step_mm: 0.04                  # paper 000, III-B.2: fixed 0.04 mm step, "slightly less than the fit tolerance"
  arc_radius_mm: 35.2            # the arc is measured at the key's outer corner (34 mm out, 9 mm to the side),
                                 # where Q and P lie: 0.04 mm there is 1.14 mrad
  step_time_s: 0.01              # not stated: the sixth joint's 1.1 mrad step, a third of its 30 ms settling
  dwell_s: 0.04                  # not stated: the joint settles (5/200 rad/s = 25 ms) and the 50 Hz F/T filter
                                 # falls from 10 N to the 0.1 N threshold (15 ms) once the key meets no face
  completion_force_n: 0.10       # paper 000, IV: F <= 0.10 N ...
  completion_moment_nm: 0.01
  drop_mm: 0.2                   # or the peg 0.2 mm lower than where the key met the face: far above the µm
                                 # of contact, reached 20 ms after the key finds the keyway (10 N over 1000 N·s/m)     # ... and M <= 0.01 N·m
  turn_speed_deg_s: 15.0         # not stated: the pressed key's corner slides at 9 mm/s on the gear face
  end_board:                     # the end camera's calibration: a checkerboard laid in the key's top plane
    centre_mm: [18.4, 18.4, 55.0] # in the robot's end frame (the tip's mount): the key's top is 5 + 50 mm above
                                 # the tip; centred under the camera's look-at
    squares: [10, 7]             # not stated: 9 x 6 inner corners, 40 x 28 mm, a printed board's size for a
    square_mm: 4.0               # 74 x 56 mm view: 11 pixels a square
  bottom_board:                  # the bottom camera's: a board face down on the gear face (taught)
    centre_mm: [32.2, 0.0, 20.0] # in the table's frame (its origin 20 mm under the gear face, on the axis)
    squares: [10, 7]             # not stated: 20 x 14 mm in a 31 x 23 mm view, 12 pixels a square
    square_mm: 2.0
  key_min_area_px: 250           # the key's proud top face is 4 x 18 mm, 510-550 px at 0.37 mm/px across the
  key_min_aspect: 2.0            # 1-90 deg starts: a region half that size, or one nowhere near its 4.5:1
                                 # shape, is not the key
  key_max_aspect: 10.0
  keyway_min_area_px: 20         # what of the keyway the key leaves open: down to a one-pixel strip its
                                 # 4.4 mm (27 px) long
  gap_min_area_px: 6             # a gap one pixel (0.16 mm) wide over a few rows
  gap_min_aspect: 2.0            # a gap runs radially: longer than wide
  min_rectangularity: 0.6        # the key's face and a gap are rectangles: a region filling < 0.6 of its box is not
  keyway_min_rectangularity: 0.5 # the keyway seen from below is cut by the shaft's silhouette: on the segmentation
                                 # labels it fills 0.67-0.92 of its box (1-89 deg); 0.5 leaves a quarter of that
                                 # for a segmentation's ragged edge
  clearance_line_px: 9           # 1.4 mm: drops the key's 0.4 mm top clearance (3 px) in the keyway, keeps a
                                 # gap, which runs the keyway's 4.4 mm (27 px)
  max_fine_steps: 50             # not stated: 2 mm of arc past the fine turn β, then the trial fails
  max_steps: 3000                # the clockwise feed with no gap: 120 mm of arc, more than the 90 deg start
