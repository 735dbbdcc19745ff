# Paper 002's layered peg-in-hole (V-A): a fixed coil (the hole), a through-hole ring on the assist arm, a peg on
# the task arm; two Franka Panda arms on a common base (pih.sim.robots.panda, dual_arm).
name: layered_coil
scene: layered
description: 200 mm peg through a 202 mm ring (3 mm thick) into a 202 mm coil bore; two torque-controlled Pandas.
physics: default
geometry:
  stage: p_phase                 # set by each campaign: p_phase, d_phase or full
  peg_diameter_mm: 200.0         # paper 002, V-A
  peg_depth_mm: 30.0             # paper 002, V-A
  peg_mass_kg: 1.0               # not stated: a thin-walled aluminium sleeve with its grip plate, inside the 3 kg payload with the 0.73 kg hand
  peg_edge_radius_mm: 0.5        # not stated: a machined part's edge break; rounded so the contact normal at the bore's
                                 # rim turns smoothly (a sharp edge on a ring of boxes meets phantom walls, DESIGN.md 5)
  hole_diameter_mm: 202.0        # not stated: 1 mm radial clearance, so the capture width 2c = 2 mm is twice the 1 mm pitch
  hole_outer_diameter_mm: 500.0  # paper 002, V-A (coil and ring alike)
  hole_depth_mm: 30.0            # paper 002, V-A
  ring_thickness_mm: 3.0         # paper 002, V-A
  ring_mass_kg: 1.34             # not stated: the 500/202 mm, 3 mm ring in aluminium (2700 kg/m³); steel would be 3.9 kg, over the payload
  ring_grip_radius_mm: 225.0     # not stated: the assist hand grips the ring's rim 25 mm in from its edge
  polygon_error_um: 100.0        # bores as 72 boxes within 0.1 mm of the circle: a tenth of the clearance
  friction: 0.3                  # not stated: machined aluminium on steel, lightly oiled
  coil_top_mm: 100.0             # not stated: the coil on a 70 mm pallet, its face 0.1 m above the arms' base plane
  ring_gap_mm: 5.0               # not stated: in the P-phase the ring is held 5 mm above the coil face (the peg, 30 mm
                                 # deep, then stays in the ring with up to 25 mm of it in the coil)
  ring_offset_mm: [2.12, 2.12]   # not stated: before the D-phase the ring is 3 mm off the coil's axis (inside V-C's
                                 # 0-5 mm), so a peg through the ring lands on the coil's face and Algorithm 1's
                                 # D-phase has a search to do; the D-phase campaign draws this offset instead
  d_phase_ring_gap_mm: 1.0       # not stated: in the D-phase the ring is held just clear (1 mm) of the coil face
  approach_gap_mm: 2.0           # the peg starts 2 mm above what it will touch
  insertion_depth_mm: 10.0       # not stated: a third of the coil's depth is unambiguous for "in the hole"
  through_depth_mm: 2.0          # "through the ring": the peg's tip 2 mm below the ring's underside
  task_base_mm: [-550.0, 0.0, 0.0]   # the arms face each other across the coil along x: the task arm reaches
  assist_base_mm: [750.0, 0.0, 0.0]  # 0.55 m to the coil's axis, the assist arm 0.525 m to the ring's rim
robot:
  kind: dual_arm
  motion_frequency_rad_s: 30.0   # not stated: 4.8 Hz Cartesian bandwidth, about 4 kN/m for the arms' 4-5 kg effective mass, a Panda's usual impedance
  rotation_frequency_rad_s: 30.0 # the same for the held orientation
  damping_ratio: 1.0             # critically damped
  compliant_frequency_rad_s: 3.0 # async: about 40 N/m in E_x-E_y, so the ring follows the peg at under 0.5 N per 10 mm
  axial_damping_n_s_per_m: 1000.0  # the force axis' free speed = force / damping: 5 mm/s at a 5 N press, slower than
                                   # the spiral, so a peg that drops into a bore sinks less than the spiral moves
                                   # before the bore's wall stops it; 2 mm/s at the 2 N touch
  posture_stiffness_nm_per_rad: 10.0  # the null-space posture task only keeps the elbow where it started
  posture_damping_nms_per_rad: 2.0   # with the joints' ~0.1-0.5 kg·m² inertia, a slow, over-damped null-space mode
  task_posture_rad: [0.0, 0.3, 0.0, -2.2, 0.0, 2.5, 0.0]    # IK seeds, elbow up and flange down (the Panda's reach-down
  assist_posture_rad: [0.0, 0.3, 0.0, -2.2, 0.0, 2.5, 0.0]  # pose); the null space then holds the solved start
  touch_force_n: 2.0             # gentle first contact
  press_ramp_s: 0.2              # then ramp to the strategy's press force
sensors:
  task_ft:                       # the task arm's external force: the Panda's estimate from joint torques (see dual_arm)
    kind: wrench
    mount: task_wrist
    sample_period_s: 0.001       # the 1 kHz control loop
    noise_force_n: 0.3           # not stated: the Panda's external-force estimate is noisy at the few-tenths-of-a-newton level
    noise_moment_nm: 0.03        # the same 0.3 N at the 0.1 m the peg's rim is from the sensor
    lowpass_hz: 30.0             # not stated: keeps a 10 ms reaction, cuts the noise about 4x
    tare_s: 0.05                 # zeroed on 50 samples with the parts held still, before the strategy starts
validity:
  max_penetration_fraction: 0.2  # a trial penetrating more than 0.2 mm (0.2 x 1 mm) is invalid
