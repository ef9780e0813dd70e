# tests/multihost and tests/security: 5 minutes of an aircraft flight with manoeuvres and
# instrument errors (so the correction computer's inputs differ from the truth), 3000 steps:
# long enough for a step time that says something, short enough for CI.
name: cross-hosts
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 1.0, beta_deg: 0, gamma_deg: -0.05, delta_deg: 0.02}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
vehicle:
  start: {lat_deg: 62.0, lon_deg: -20.0}
  legs:
    - {duration: 60, speed: 250, course_deg: 10}
    - {duration: 30, speed: 400, course_deg: 60}
    - {duration: 90, speed: 600, course_deg: 120}
    - {duration: 30, speed: 500, course_deg: 200}
    - {duration: 90, speed: 600, course_deg: 300}
  instruments: {speed_bias: 0.5, speed_scale: 0.001, lat_bias_deg: 0.01}
cosim: {dt: 0.1, duration: 300, pace: fast, peer_timeout: 30}
