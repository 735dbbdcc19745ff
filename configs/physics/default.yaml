# MuJoCo settings measured stable for a 0.1 mm fit (DESIGN.md section 5, mujoco 4.0.1).
timestep_s: 0.001          # 1 kHz, the rate of the robot's control loop
integrator: implicitfast   # implicit in the actuators' damping, so stiff servos stay stable
cone: elliptic
impratio: 10               # stiff friction relative to normal forces: no creep while pressing
solver: newton
iterations: 100
tolerance: 1.0e-8
solref: [0.002, 1.0]       # contact time constant 2 ms, critically damped
solimp: [0.95, 0.99, 0.0001]
margin_mm: 0.005           # 5 µm plate margin (hole enlarged by the same): vertical contact normals
multiccd: false            # 2x faster, same result at this geometry
