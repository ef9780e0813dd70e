# A ship voyage: 10 m/s (about 19.4 kn) with course changes, from a zero initial state.
name: ship-voyage
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 0, beta_deg: 0, gamma_deg: 0, delta_deg: 0}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
stability:  {s: 4.0e-5, phi_max_deg: 85, vn_max: 600, ve_max: 600}
vehicle:
  start: {lat_deg: 40, lon_deg: -10}
  legs:
    - {duration: 7200, speed: 10, course_deg: 0}
    - {duration: 3600, speed: 10, course_deg: 60}
    - {duration: 3600, speed: 8,  course_deg: 300}
    - {duration: 7200, speed: 10, course_deg: 180}
cosim: {dt: 0.1, duration: 21600, pace: fast}
