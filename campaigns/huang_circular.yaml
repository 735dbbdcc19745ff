# yaml-language-server: $schema=../docs/campaign.schema.json
# Circular hole finding of the keyed-peg paper (paper 000, IV-A, Table 2): position-vector trajectory with
# three classifiers against the Archimedes spiral, all from the same 30 starts.
# First: pih train configs/training/huang_circular.yaml   (writes models/huang_circular/)
name: huang_circular
description: >
  60 mm keyed peg on a 60.1 mm bore with keyway; starts uniform within 0.6 mm of the hole axis
  (paper 000, III-A.2); position vector with GA-, PSO- and GS-tuned SVMs, and the Archimedes spiral.
seed: 20240602
trials: 30                       # paper 000, IV-A: 30 sets of experiments
scenario: keyed_60mm
initial_error:
  position: {kind: uniform_disc, radius_mm: 0.6}
limits:
  time_budget_s: 30.0            # the spiral needs up to 19.6 s for a 1 mm search; stepping needs far less
  max_force_n: 50.0              # paper 000, IV
  max_moment_nm: 5.0             # paper 000, IV
trace_trials: [0]                # save trial 0's time series for each method (figure 8)
strategies:
  - pv_ga_svm
  - pv_pso_svm
  - pv_grid_svm
  - spiral_60mm
reference:
  source: "Huang et al., IEEE Access (paper 000), Table 2"
  strategies:
    Position vector (GA-SVM): {accuracy: 0.9000, success_rate: 1.0, mean_time_s: 5.4, note: "Table 2: 'Yes'"}
    Position vector (PSO-SVM): {accuracy: 0.8667, success_rate: 1.0, mean_time_s: 7.8, note: "Table 2: 'Yes'"}
    Position vector (GS-SVM): {accuracy: 0.7334, success_rate: 1.0, mean_time_s: 11.5, note: "Table 2: 'Yes'"}
    Archimedes spiral: {success_rate: 1.0, mean_time_s: 228.1, note: "Table 2: 'Yes'"}
