# Simulated sensors: what the robot's sensors would see (fishtail_twin/core/sensors/).
# Off unless asked for (fishtail-twin launch --sensors); the ground-truth topics are
# published either way. Each sensor: y(t) = lowpass(x)(t - latency_s) + bias + noise,
# white Gaussian noise from its own generator seeded with `seed` (a run repeats exactly).
# filter_order 0: none, 1: first-order, 2: second-order Butterworth, at cutoff_hz (below
# the Nyquist frequency of the twin's step, 25 Hz at dt_s = 0.02). One message per step
# (50 Hz). fit / compare / launch --follow use the same file for the twin's prediction of
# a measurement (bias, filter and latency; not the noise).
/fishtail/sensors:
  ros__parameters:
    # pressure transducer on the chambers: 0.5 % of the rated 300 kPa
    pressure:
      enabled: true
      topic:
        {name: /fishtail/sensors/pressure, type: sensor_msgs/msg/FluidPressure,
         reliability: reliable, durability: transient_local, depth: 50}
      seed: 1
      filter_order: 0
      cutoff_hz: 20.0
      latency_s: 0.0
      noise_std_pa: 1500.0
      bias_pa: 0.0
    # the pump command before the hydraulic lag, as a robot's controller logs it
    command:
      enabled: true
      topic:
        {name: /fishtail/sensors/pump_command, type: sensor_msgs/msg/FluidPressure,
         reliability: reliable, durability: transient_local, depth: 50}
      seed: 2
      filter_order: 0
      cutoff_hz: 20.0
      latency_s: 0.0
      noise_std_pa: 0.0
      bias_pa: 0.0
    # bend per joint from markers tracked by a camera: two frames of pipeline delay
    joint_states:
      enabled: true
      topic:
        {name: /fishtail/sensors/joint_states, type: sensor_msgs/msg/JointState,
         reliability: reliable, durability: transient_local, depth: 50}
      seed: 3
      filter_order: 0
      cutoff_hz: 20.0
      latency_s: 0.04
      noise_std_rad: 0.002
      bias_rad: 0.0
    # 6-axis load cell between the clamp and the fore body, anti-alias filtered
    wrench:
      enabled: true
      topic:
        {name: /fishtail/sensors/wrench, type: geometry_msgs/msg/WrenchStamped,
         reliability: reliable, durability: transient_local, depth: 50}
      seed: 4
      filter_order: 2
      cutoff_hz: 10.0
      latency_s: 0.005
      force_noise_std_n: 0.004
      torque_noise_std_nm: 0.0006
      force_bias_n: [0.0, 0.0, 0.0]
      torque_bias_nm: [0.0, 0.0, 0.0]
      position_x_m: 0.0
    # IMU in the fore body (free swimming only), 10 cm ahead of the first tail joint
    imu:
      enabled: true
      topic:
        {name: /fishtail/sensors/imu, type: sensor_msgs/msg/Imu,
         reliability: reliable, durability: transient_local, depth: 50}
      seed: 5
      filter_order: 2
      cutoff_hz: 10.0
      latency_s: 0.0
      accel_noise_std_m_s2: 0.02
      gyro_noise_std_rad_s: 0.002
      yaw_noise_std_rad: 0.005
      accel_bias_m_s2: [0.0, 0.0, 0.0]
      gyro_bias_rad_s: [0.0, 0.0, 0.0]
      position_x_m: 0.1
      gravity_m_s2: 9.80665
