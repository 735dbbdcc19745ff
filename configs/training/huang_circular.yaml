# Deviation-domain classifiers of the keyed-peg paper (000, III-A.3), trained on simulated F/T samples.
# `pih train configs/training/huang_circular.yaml` writes models/huang_circular/{ga,pso,grid}_svm.skops.
name: huang_circular
description: RBF-SVM deviation-domain classifiers for the 60 mm keyed peg, tuned by GA, PSO and grid search.
seed: 2023
scenario: keyed_60mm
out: huang_circular             # inside the models folder (models/, or --models DIR / $PIH_MODELS)
domains:
  coincidence_mm: 0.05           # paper 000, III-A.2: coincidence domain diameter 0.1 mm
  small_mm: 0.3                  # paper 000: small deviation domain diameter 0.6 mm
  large_mm: 0.6                  # paper 000: large deviation domain diameter 1.2 mm
  linear_half_width_deg: 5.0     # not stated: within 5° of an axis the smaller moment (|M| sin 5° ≈ 0.02 N·m
                                 # at the 0.2-0.3 N·m pressed moment) is within ~2.5 sensor accuracies
                                 # (0.0076 N·m) of zero, so its sign cannot pick a sector
  step_large_mm: 0.4             # paper 000: D_L
  step_small_mm: 0.08            # paper 000: D_S
  step_coincidence_mm: 0.0       # paper 000: D_0
dataset:
  samples_per_class: 180         # paper 000, III-A.3: 180 per domain
  train_per_class: 150           # paper 000: the first 150 train, the remaining 30 test
  press_n: 10.0                  # paper 000, IV-B: the 10 N press of its F_z traces; each sample is read with
                                 # the scenario's robot dwell (robot.settle_s, robot.measure_window_s), the one
                                 # the position vector dwells at every step
features: [mx_tip, my_tip]       # M_x, M_y carried to the tip plane, where D = M/F_z (paper 000, eqs. 2-3):
                                 # friction F_x, F_y ("mainly related to the contact friction") drops out there,
                                 # and F_z is held by the force loop (its spread is only noise)
cv_folds: 5                      # not stated: 5-fold stratified cross-validation on the training set
searches:
  ga: {population: 20, generations: 100, bits: 10, patience: 10}   # paper 000: population 20, up to 100 iterations;
                                 # 10 bits per variable = 0.1 resolution on (0, 100]; stop after 10 flat generations
  pso: {population: 20, iterations: 100, patience: 10}             # not stated: as the GA
  grid:                          # not stated: log-spaced over the paper's (0, 100], 7 x 7
    C: [0.1, 0.316, 1.0, 3.16, 10.0, 31.6, 100.0]
    gamma: [0.1, 0.316, 1.0, 3.16, 10.0, 31.6, 100.0]
cv_surface:                      # for the figure only (no search reads it): CV accuracy on the searches' folds over
  points: 13                     # a 13 x 13 log grid spanning the 7 x 7 grid's [0.1, 100]^2 (4 per decade), with
  low: 0.1                       # each search's optimum marked: cv_surface.png, cv_surface.csv beside the models
  high: 100.0
reference:                       # paper 000, III-A.3 and figure 5: printed beside ours, never used
  ga: {C: 100.0, gamma: 0.66, cv_accuracy: 0.9587, test_accuracy: 0.9389}
  pso: {C: 99.45, gamma: 0.75, cv_accuracy: 0.9347}
  grid: {C: 97.62, gamma: 99.36, cv_accuracy: 0.7840}
