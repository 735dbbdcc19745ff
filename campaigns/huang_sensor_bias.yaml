# yaml-language-server: $schema=../docs/campaign.schema.json
# What paper 000 leaves open about its sensor (III-A.1): ΔF = 0.0682 N and ΔM = 0.0076 N·m are an accuracy,
# not only white noise. keyed_60mm models both: white noise of that size (1 sigma) and a zero error each tare
# leaves, drawn uniformly within ±(ΔF, ΔM) per axis. This sweep sizes the zero error from none to twice the figure
# and tests the three classifiers, trained once on the default scenario, under each: a lab trains once and tests on
# a sensor whose zero has drifted since (the zero error is no part of the hash a model must match).
# First: pih train configs/training/huang_circular.yaml
name: huang_sensor_bias
description: >
  Position vector with the GA-, PSO- and GS-tuned SVMs on the 60 mm keyed peg, from the same 30 starts within
  0.6 mm as Table 2, with the wrist's zero error per tare within ±0, ±0.25, ±0.5, ±1 and ±2 times the paper's
  accuracy figures (ΔF = 0.0682 N, ΔM = 0.0076 N·m); the classifiers were trained at ±1 times.
seed: 20240602                   # huang_circular's: the same 30 starts as Table 2
trials: 30                       # paper 000, IV-A: 30 sets of experiments
scenario: keyed_60mm
initial_error:
  position: {kind: uniform_disc, radius_mm: 0.6}
limits:
  time_budget_s: 30.0            # as huang_circular
  max_force_n: 50.0              # paper 000, IV
  max_moment_nm: 5.0             # paper 000, IV
strategies:
  - pv_ga_svm
  - pv_pso_svm
  - pv_grid_svm
variants:                        # half-widths k·(ΔF, ΔM); each arm draws its own (its sensor stream is its label's)
  - {name: ±0 Δ, scenario: {sensors: {wrist: {tare_bias_force_n: 0.0, tare_bias_moment_nm: 0.0}}}}
  - {name: ±0.25 Δ, scenario: {sensors: {wrist: {tare_bias_force_n: 0.01705, tare_bias_moment_nm: 0.0019}}}}
  - {name: ±0.5 Δ, scenario: {sensors: {wrist: {tare_bias_force_n: 0.0341, tare_bias_moment_nm: 0.0038}}}}
  - {name: ±1 Δ}                 # the scenario as it is (what the classifiers were trained at)
  - {name: ±2 Δ, scenario: {sensors: {wrist: {tare_bias_force_n: 0.1364, tare_bias_moment_nm: 0.0152}}}}
reference:
  source: "Huang et al., IEEE Access (paper 000), Table 2 (its sensor's error model is not stated)"
  strategies:
    Position vector (GA-SVM): {accuracy: 0.9000, success_rate: 1.0, mean_time_s: 5.4, note: "Table 2: 'Yes'"}
    Position vector (PSO-SVM): {accuracy: 0.8667, success_rate: 1.0, mean_time_s: 7.8, note: "Table 2: 'Yes'"}
    Position vector (GS-SVM): {accuracy: 0.7334, success_rate: 1.0, mean_time_s: 11.5, note: "Table 2: 'Yes'"}
