# Integration tests: a gyrosphere started tilted almost 90 deg reaches the singularity
# cos(beta) = 0 within a few steps: the plant must stop the run with a clear error.
name: plant-singular
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 1.0, beta_deg: 89.9, gamma_deg: 0, delta_deg: 0}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
vehicle:
  start: {lat_deg: 62.0, lon_deg: -20.0}
  legs:
    - {duration: 60, speed: 250, course_deg: 10}
cosim: {dt: 0.1, duration: 60, pace: fast, peer_timeout: 20}
