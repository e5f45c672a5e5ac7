# Hydraulic pump. p(t) = bias + amplitude * w(2 pi f t + phase) * ramp(t), then a
# first-order lag. p > 0 fills the left (+y) chambers; |p| <= rated_pressure_pa.
/fishtail/pump:
  ros__parameters:
    mode: harmonic            # harmonic | direct (follow pressure_command)
    waveform: sine            # sine | square | trapezoid
    amplitude_pa: 300000.0
    frequency_hz: 1.0
    phase_rad: 0.0
    bias_pa: 0.0
    ramp_cycles: 1.0
    trapezoid_rise_fraction: 0.1
    lag_time_constant_s: 0.02
    rated_pressure_pa: 300000.0
