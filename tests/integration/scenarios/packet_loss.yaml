# Integration tests under packet loss: 30 s (300 steps) with three manoeuvres, short
# because every lost datagram costs a heartbeat period (50 ms) to repair.
name: packet-loss
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 1.0, beta_deg: 0, gamma_deg: -0.05, delta_deg: 0.02}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
vehicle:
  start: {lat_deg: 62.0, lon_deg: -20.0}
  legs:
    - {duration: 10, speed: 250, course_deg: 10}
    - {duration: 10, speed: 600, course_deg: 120}
    - {duration: 10, speed: 500, course_deg: 300}
  instruments: {speed_bias: 0.5, speed_scale: 0.001, lat_bias_deg: 0.01}
cosim: {dt: 0.1, duration: 30, pace: fast, peer_timeout: 30}
