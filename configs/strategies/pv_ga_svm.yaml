# Position-vector trajectory with the GA-tuned SVM (paper 000, III-A.2 and Table 2).
# The domains, steps and press come from the classifier's card (configs/training/huang_circular.yaml); the move
# speed and the settle-and-measure dwell are the robot's (the scenario's robot:), the same as the spiral's.
name: position_vector
label: Position vector (GA-SVM)
params:
  classifier: huang_circular/ga_svm.skops   # in the models folder; written by: pih train configs/training/huang_circular.yaml
  drop_mm: 0.2             # hole detected by the axial drop, as for the spiral
  max_classifications: 40  # not stated: ~10x the steps a 0.6 mm start needs; then the trial fails
  insert_timeout_s: 2.0
  completion_force_n: 0.10     # paper 000, IV: hole finding complete at F <= 0.10 N ...
  completion_moment_nm: 0.01   # ... and M <= 0.01 N·m (recorded in the row; success is the rig's depth test)
