# A small GA-tuned classifier for campaigns/regression/ (CI): the keyed-peg paper's set-up (as huang_circular.yaml)
# at a twelfth of its samples, so CI trains it in seconds. Not a reproduction of paper 000: for that, train
# configs/training/huang_circular.yaml.
# `pih train configs/training/regression.yaml` writes models/regression/ga_svm.skops.
name: regression
description: Small RBF-SVM deviation-domain classifier (GA-tuned) for the CI regression campaigns.
seed: 2023
scenario: keyed_60mm
out: regression                  # inside the models folder (models/, or --models DIR / $PIH_MODELS)
domains:                         # as huang_circular.yaml (paper 000, III-A.2)
  coincidence_mm: 0.05
  small_mm: 0.3
  large_mm: 0.6
  linear_half_width_deg: 5.0
  step_large_mm: 0.4
  step_small_mm: 0.08
  step_coincidence_mm: 0.0
dataset:
  samples_per_class: 15          # a twelfth of the paper's 180: seconds to collect, still 4 samples per sector
  train_per_class: 12
  press_n: 10.0                  # paper 000, IV-B
features: [mx_tip, my_tip]       # as huang_circular.yaml
cv_folds: 3                      # 12 per class: 3 folds keep 4 per class in each
searches:
  ga: {population: 10, generations: 8, bits: 10, patience: 3}   # enough to leave the search's worst corner
