# The base scenario of speed-log-bias.yaml: a 3-hour ship voyage at 10 m/s (about 19.4 kn)
# with two course changes, from a zero initial state, its speed log and latitude perfect
# (the campaign sweeps them: a parameter must name a key the scenario has).
name: ship-voyage-3h
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 0, beta_deg: 0, gamma_deg: 0, delta_deg: 0}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
vehicle:
  start: {lat_deg: 40, lon_deg: -10}
  legs:
    - {duration: 3600, speed: 10, course_deg: 0}
    - {duration: 3600, speed: 10, course_deg: 60}
    - {duration: 3600, speed: 10, course_deg: 180}
  instruments: {speed_bias: 0, speed_scale: 0, lat_bias_deg: 0}
cosim: {dt: 0.1, duration: 10800, pace: fast}
