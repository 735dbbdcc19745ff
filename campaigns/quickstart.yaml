# yaml-language-server: $schema=../docs/campaign.schema.json
# A first real campaign: 12 trials of two spiral pitches on the 60 mm fit. About 6 s on 2 cores.
name: quickstart
description: Archimedes spiral at two pitches, 60 mm peg in a 60.1 mm hole, 12 starts within 0.6 mm.
seed: 7
trials: 12
scenario: round_60mm
initial_error:
  position: {kind: uniform_disc, radius_mm: 0.6}
limits:
  time_budget_s: 30.0
strategies:
  - spiral_60mm
  - from: spiral_60mm              # the same preset with a coarser pitch, to compare side by side
    label: spiral, 0.09 mm pitch
    params: {pitch_mm: 0.09}
