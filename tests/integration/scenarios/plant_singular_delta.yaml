# Integration tests: a gyrosphere whose rotors start almost at eps - delta = 0 (delta
# 1e-8 deg short of eps): the plant must stop the run with a clear error at once.
name: plant-singular-delta
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 1.0, beta_deg: 0, gamma_deg: 0, delta_deg: 44.99999999}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
vehicle:
  start: {lat_deg: 62.0, lon_deg: -20.0}
  legs:
    - {duration: 60, speed: 250, course_deg: 10}
cosim: {dt: 0.1, duration: 60, pace: fast, peer_timeout: 20}
