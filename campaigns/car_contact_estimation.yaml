# yaml-language-server: $schema=../docs/campaign.schema.json
# The contact-direction experiment of the CaR paper (paper 001, III-B, Fig. 11, Table I): a peg tilted toward
# 0°, 10°, ..., 350°, pressed on a flat floor, turned counterclockwise for 0.1 s and then clockwise for 0.1 s; the
# contact direction is estimated from the moments at the flexible joint by the II-C method (the two turns'
# estimates averaged), which III-B tests, and by III-C's simplified one (the counterclockwise turn alone).
# 36 directions x 5 repetitions; the four rows of Table I are variants.
name: car_contact_estimation
description: >
  Contact-direction estimate on a flat floor (paper 001, III-B and Table I): tilt toward each of 36
  directions, press, turn, estimate; 5 repetitions; 16 mm and 40 mm pegs, 10 N and 20 N, 5° and 10° tilt.
seed: 20240703
trials: 180                      # paper 001, III-B: 36 directions (every 10°), five times
scenario:
  from: car_16mm
  geometry: {hole: false}        # paper 001, III-B: "pressed against the floor"
initial_error:
  position: {kind: fixed}
  orientation: {kind: azimuth_sweep, inclination_deg: 5.0, azimuth_step_deg: 10.0}   # paper 001, III-B
limits:
  time_budget_s: 5.0
strategies:
  - {name: contact_estimate, label: estimate}
variants:                        # Table I's rows: diameter, contact force, tilt
  - name: 16 mm, 20 N, 5°
  - name: 16 mm, 10 N, 5°
    params: {press_n: 10.0}
  - name: 40 mm, 20 N, 5°         # the rim of a 40 mm peg tilted 5° hangs 1.7 mm below its centre, and the
                                  # 0.5 kg peg sags the joint 0.75 mm (twice that while it settles): start higher
    scenario: {geometry: {peg_diameter_mm: 40.0, hole_diameter_mm: 40.1}, robot: {approach_gap_mm: 4.5}}
  - name: 16 mm, 20 N, 10°        # ... and 1.4 mm for a 16 mm peg at 10°, plus the joint's 0.6 mm sag
    scenario: {robot: {approach_gap_mm: 3.0}}
    initial_error: {orientation: {inclination_deg: 10.0}}
  - name: 16 mm, 20 N, 5°, isotropic joint   # not in the paper, a diagnosis: the paper's joint with each lateral
    scenario:                     # pair of stiffnesses replaced by its geometric mean (k_fx = k_fy = 1.73 N/mm,
      geometry:                   # k_mx = k_my = 3.32 N·m/rad), to show how much of the error the joint's
        stiffness_n_per_mm: [1.73, 1.73, 7.15]       # anisotropy (k_fx/k_fy = 4.4, k_my/k_mx = 3.3) causes:
        stiffness_nm_per_rad: [3.32, 3.32, 3.41]     # the estimate reads the moment change as the movement
reference:
  source: "Hayami et al. (paper 001), III-B and Table I"
  strategies:
    estimate [16 mm, 20 N, 5°]: {mean_abs_error_deg: 11.1, std_error_deg: 6.50}
    estimate [16 mm, 10 N, 5°]: {mean_abs_error_deg: 18.9}
    estimate [40 mm, 20 N, 5°]: {mean_abs_error_deg: 8.70}
    estimate [16 mm, 20 N, 10°]: {mean_abs_error_deg: 6.49}
