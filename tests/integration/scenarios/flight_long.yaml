# Integration tests: the flight of flight_short.yaml flown five times over (15 minutes,
# 9000 steps), long enough to act on a run that goes as fast as it can.
name: flight-long
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 1.0, beta_deg: 0, gamma_deg: -0.05, delta_deg: 0.02}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
vehicle:
  start: {lat_deg: 62.0, lon_deg: -20.0}
  legs:
    - {duration: 200, speed: 250, course_deg: 10}
    - {duration: 100, speed: 400, course_deg: 60}
    - {duration: 300, speed: 600, course_deg: 120}
    - {duration: 100, speed: 500, course_deg: 200}
    - {duration: 200, speed: 600, course_deg: 300}
  instruments: {speed_bias: 0.5, speed_scale: 0.001, lat_bias_deg: 0.01}
cosim: {dt: 0.1, duration: 900, pace: fast, peer_timeout: 20, liveliness_timeout: 2}
