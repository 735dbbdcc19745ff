# The CaR paper's set-up (paper 001, II-A and III-C): 16 mm peg, 50 mm long, no chamfer, 16.1 mm hole,
# held through the gripper's 6-DOF flexible joint and rotating palm.
name: car_16mm
scene: flexible_gripper
description: 16 mm peg through a 6-DOF flexible joint into a 16.1 mm hole (0.1 mm clearance), vertical.
physics:                         # the tool beyond the joint weighs 0.43 kg and meets the hole on one edge point;
  from: default                  # when the peg slips in, the joint's stored 10 N drops it at up to 0.3 m/s onto
  timestep_s: 0.0001             # the hole's corner. MuJoCo's soft contact sinks about speed x time constant:
  solref: [0.0002, 1.0]          # 50-70 µm at the default 2 ms, 10-60 µm at 0.5 ms; at 0.2 ms (2 steps of 0.1 ms)
                                 # most drops stay under 10 µm (0.2 of the radial clearance); the rest are invalid
geometry:
  peg_diameter_mm: 16.0          # paper 001, III-C
  hole_diameter_mm: 16.1         # paper 001, III-C: 0.1 mm clearance
  peg_length_mm: 50.0            # paper 001, III-C
  peg_density_kg_m3: 7850        # not stated: steel (79 g)
  plate_thickness_mm: 20.0       # not stated: deeper than the insertion depth
  ring_width_mm: 15.0            # plate modelled 15 mm around the hole: the peg rim reaches 8 + 5.7 mm
  polygon_error_um: 10.0         # hole polygon within 10 µm of the circle (1/5 of the radial clearance)
  insertion_depth_mm: 3.0        # not stated: "in to depth" taken as 3 mm: past the 1.4 mm the joint's stored press
                                 # drops the peg by itself, and captured (no tilt over 1.9° fits 3 mm deep)
  friction: 0.5                  # not stated: dry machined metal on metal (aluminium/steel 0.45-0.6);
                                 # success 30/43/43/30 % at 0.2/0.3/0.5/0.8 (campaigns/car_friction.yaml)
  condim: 4                      # sliding plus torsional friction: a pressed edge contact has a finite patch
  torsional_friction_m: 3.0e-5   # ~(2/3)·μ·a for a Hertz patch a ≈ 0.1 mm of a steel edge under 10 N
  orientation: vertical          # gravity along the insertion axis (paper 001, III-C)
  stiffness_n_per_mm: [3.62, 0.828, 7.15]    # paper 001, II-A: k_fx, k_fy, k_fz
  stiffness_nm_per_rad: [1.84, 6.00, 3.41]   # paper 001, II-A: k_mx, k_my, k_mz
  joint_damping_ratio: 0.2       # not stated: silicone rubber, lightly damped
  sensor_to_joint_mm: 95.7       # paper 001, II-A
  joint_to_palm_mm: 55.7         # paper 001, II-A
  actuator_mass_kg: 0.3          # not stated: the palm's actuator unit, centred on the joint (paper 001, II-A)
robot:                           # what holds the peg (pih.robots)
  kind: carriage
  servo_stiffness_n_per_m: 1.0e+5 # robot arm tool-point stiffness; the flexible joint is 30-100x softer
  servo_damping_ratio: 1.0
  axial_damping_n_s_per_m: 1000  # free approach speed = force / damping
  approach_gap_mm: 2.0           # clears the 0.6 mm sag of the joint and the 0.7 mm drop of a 5° tilted rim
  touch_force_n: 2.0
  press_ramp_s: 0.2              # the soft joint (7.15 N/mm axially) needs a slower ramp than a rigid wrist
  spin_ramp_s: 0.2               # not stated: the palm servo reaches speed in 0.2 s; a step in speed kicked the
                                 # peg off the plate through the joint's soft torsion (3.41 N·m/rad)
sensors:                         # name -> kind and its keys (pih.sensors)
  wrist:                         # the F/T sensor at the wrist
    kind: wrench
    sample_period_s: 0.01        # paper 001, III: the Leptrino sensor samples every 10 ms
    noise_force_n: 0.02          # not stated: a few counts of a 6-axis sensor of this size
    noise_moment_nm: 0.0005      # not stated: as above
    tare_s: 0.3                  # the joint settles under the tool's weight before the sensor is zeroed
validity:
  max_penetration_fraction: 0.2
