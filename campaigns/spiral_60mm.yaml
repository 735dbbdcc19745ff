# yaml-language-server: $schema=../docs/campaign.schema.json
# The Archimedes spiral alone on a plain round peg (no key, no keyway): not a table of paper 000, whose spiral
# baseline runs on the keyed peg in huang_circular.yaml; the starts are that paper's (III-A.2).
name: spiral_60mm
description: >
  30 trials of the Archimedes spiral, plain round 60 mm peg (no key) into a 60.1 mm hole, starts uniform in a
  0.6 mm disc around the hole axis as paper 000 draws them (III-A.2: "the radius is less than 0.6 mm"); the
  paper's keyed-peg spiral is huang_circular's.
seed: 20240601
trials: 30                       # paper 000, IV-A: 30 sets of experiments
scenario: round_60mm             # configs/scenarios/round_60mm.yaml
initial_error:
  position: {kind: uniform_disc, radius_mm: 0.6}
limits:
  time_budget_s: 30.0            # the spiral reaches 1 mm after pi*1^2/(0.08*2) = 19.6 s, plus insertion
  max_force_n: 50.0              # paper 000, IV
  max_moment_nm: 5.0             # paper 000, IV
strategies:
  - spiral_60mm                  # configs/strategies/spiral_60mm.yaml
reference:
  source: "Huang et al., IEEE Access (paper 000), Table 2"
  strategies:
    Archimedes spiral: {success_rate: 1.0, mean_time_s: 228.1, note: "Table 2 says 'Yes' (found in every trial)"}
