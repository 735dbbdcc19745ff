# What paper 002's P-phase results hinge on (pih sensitivity layered_p_phase): the control and physical
# parameters the paper does not state. Every range below was fixed before the screening was run, from physics or
# a stated judgement, never from the paper's outcome.
trials: 5                        # the campaign's first 5 starts at every point (paired)
trajectories: 4
levels: 4
seed: 2026
factors:
  - key: scenario.robot.motion_frequency_rad_s
    name: arm bandwidth
    low: 15.0
    high: 60.0
    scale: log
    reason: >-
      Cartesian impedance of a Panda: 1-4 kN/m on 4-5 kg of effective mass is 15-30 rad/s; up to 60 for a stiff
      setting (judgement; the paper gives no gains).
  - key: scenario.robot.damping_ratio
    name: damping ratio
    low: 0.6
    high: 1.4
    reason: the usual under-damped (0.7) to over-damped tunings of an impedance controller (judgement).
  - key: scenario.robot.compliant_frequency_rad_s
    name: assist compliance
    low: 1.5
    high: 6.0
    scale: log
    reason: >-
      the assist arm's compliant axes: 10-160 N/m on its effective mass, from a ring that follows the peg at
      about 0.1-1.6 N per 10 mm (judgement; not stated).
  - key: scenario.geometry.friction
    name: friction
    low: 0.15
    high: 0.6
    reason: aluminium on steel, from oiled (0.15) to dry (about 0.6, handbook dry-contact values).
  - key: params.press_n
    name: press force
    low: 3.0
    high: 8.0
    reason: a gentle press a collaborative arm holds steadily; not stated in the paper (judgement).
  - key: scenario.sensors.task_ft.noise_force_n
    name: F/T noise
    low: 0.1
    high: 1.0
    scale: log
    reason: >-
      the Panda's external-force estimate from joint torques is noisy at a few tenths of a newton to about
      1 N (judgement).
metrics:
  - name: total joint power change, uni to bi (fraction)
    field: joint_power_total_w
    a: uni
    b: bi
    relative: true
    paper: -0.368                # paper 002, Table I: 1.25 -> 0.79 J/s (printed beside pih's; it feeds nothing)
  - name: "bi: total joint power (W)"
    field: joint_power_total_w
    arm: bi
    paper: 0.79                  # paper 002, Table I (printed beside pih's; it feeds nothing)
