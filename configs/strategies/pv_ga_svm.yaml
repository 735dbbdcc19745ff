# Position-vector trajectory with the GA-tuned SVM (paper 000, III-A.2 and Table 2).
# The domains, steps and measurement protocol come from the classifier's card (configs/training/huang_circular.yaml).
name: position_vector
label: Position vector (GA-SVM)
params:
  classifier: huang_circular/ga_svm.joblib   # in the models folder; written by: pih train configs/training/huang_circular.yaml
  move_speed_mm_s: 2.0     # as the spiral: a pass within the clearance lasts long enough for the peg to sink
  drop_mm: 0.2             # hole detected by the axial drop, as for the spiral
  max_classifications: 40  # not stated: ~10x the steps a 0.6 mm start needs; then the trial fails
  insert_timeout_s: 2.0
  completion_force_n: 0.10     # paper 000, IV: hole finding complete at F <= 0.10 N ...
  completion_moment_nm: 0.01   # ... and M <= 0.01 N·m (recorded in the row; success is the rig's depth test)
