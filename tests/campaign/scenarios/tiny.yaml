# Campaign tests: 30 s (300 steps) of a flight with two legs and zero instrument errors
# (the campaigns sweep them).
name: campaign-tiny
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 1.0, beta_deg: 0, gamma_deg: -0.05, delta_deg: 0.02}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
vehicle:
  start: {lat_deg: 50.0, lon_deg: -20.0}
  legs:
    - {duration: 10, speed: 250, course_deg: 10}
    - {duration: 20, speed: 400, course_deg: 120}
  instruments: {speed_bias: 0, speed_scale: 0, lat_bias_deg: 0}
cosim: {dt: 0.1, duration: 30, pace: fast, peer_timeout: 20}
