# Topic names, standard message types and QoS of the twin. Every node reads this file.
# Every topic the twin publishes is reliable + transient_local: a subscriber that matches
# late still gets the last `depth` messages. For the lockstep handshake (pressure, clock,
# joint_states, joint_accelerations, hydro_joint_torques, hydro_added_mass, run_until)
# that removes the start-up race; for a recorder that matches a little after the start
# (the twin runs ~50-500 steps per wall second) depth 50 keeps the first second of sim
# time. Volatile subscribers stay compatible. See fishtail_twin/ros/dynamics_node.py.
/**:
  ros__parameters:
    namespace: /fishtail
    markers_rate_hz: 2.0   # sim-time Hz; one panel+wake MarkerArray costs ~10-15 ms to build in rclpy
    # Marker colours (blue < 0 < red): body panels by Cp = (p - p_inf) / (rho U_ref^2 / 2),
    # wake panels by doublet strength mu; both saturate at the limits. U_ref = 0.2 m/s is
    # about the fin's peak speed at 300 kPa and 1 Hz (2 pi f x 2.5 cm); set it to the towing
    # speed for the textbook Cp of a towed fish. Default run (300 kPa, still water, cycles
    # 2-3): |Cp| median 0.02, 90th percentile 0.7, 99th 1.6; wake |mu| median 9.5e-4,
    # 90th percentile 2.1e-3, at most 4.0e-3 m^2/s (t = 2-4 s), so the wake saturates near
    # its 90th percentile and its alternating vortices show.
    markers_reference_speed_m_s: 0.2
    markers_cp_limit: 1.0
    markers_mu_limit_m2_s: 0.002
    pressure:
      {name: /fishtail/pump/pressure, type: sensor_msgs/msg/FluidPressure,
       reliability: reliable, durability: transient_local, depth: 50}
    pressure_command:
      {name: /fishtail/pump/pressure_command, type: sensor_msgs/msg/FluidPressure,
       reliability: reliable, durability: volatile, depth: 10}
    joint_states:
      {name: /fishtail/joint_states, type: sensor_msgs/msg/JointState,
       reliability: reliable, durability: transient_local, depth: 50}
    link_poses:
      {name: /fishtail/link_poses, type: geometry_msgs/msg/PoseArray,
       reliability: reliable, durability: transient_local, depth: 50}
    clock:
      {name: /clock, type: rosgraph_msgs/msg/Clock,
       reliability: reliable, durability: transient_local, depth: 50}
    hydro_wrench:
      {name: /fishtail/hydro/wrench, type: geometry_msgs/msg/WrenchStamped,
       reliability: reliable, durability: transient_local, depth: 50}
    hydro_joint_torques:
      {name: /fishtail/hydro/joint_torques, type: sensor_msgs/msg/JointState,
       reliability: reliable, durability: transient_local, depth: 50}
    hydro_link_wrench:
      {name: /fishtail/hydro/link_wrenches, type: geometry_msgs/msg/WrenchStamped,
       reliability: reliable, durability: transient_local, depth: 50}
    hydro_markers:
      {name: /fishtail/hydro/markers, type: visualization_msgs/msg/MarkerArray,
       reliability: reliable, durability: transient_local, depth: 2}
    joint_accelerations:
      {name: /fishtail/dynamics/joint_accelerations, type: std_msgs/msg/Float64MultiArray,
       reliability: reliable, durability: transient_local, depth: 50}
    hydro_added_mass:
      {name: /fishtail/hydro/added_mass, type: std_msgs/msg/Float64MultiArray,
       reliability: reliable, durability: transient_local, depth: 50}
    run_until:
      {name: /fishtail/sim/run_until, type: std_msgs/msg/Float64,
       reliability: reliable, durability: transient_local, depth: 1}
    # Free swimming (dynamics node mode: free; docs/free_swimming.md): the fish's pose and
    # twist, world -> fish_body (nav_msgs/Odometry, twist in fish_body), and the lockstep
    # extra the hydro node rebuilds the free body from (stamped array, like the others).
    odom:
      {name: /fishtail/odom, type: nav_msgs/msg/Odometry,
       reliability: reliable, durability: transient_local, depth: 50}
    body_state:
      {name: /fishtail/dynamics/body_state, type: std_msgs/msg/Float64MultiArray,
       reliability: reliable, durability: transient_local, depth: 50}
    # The tail's URDF (fishtail_twin/ros/description/urdf.py), published once by the
    # launcher, latched; the recorder writes it into every bag.
    robot_description:
      {name: /robot_description, type: std_msgs/msg/String,
       reliability: reliable, durability: transient_local, depth: 1}
