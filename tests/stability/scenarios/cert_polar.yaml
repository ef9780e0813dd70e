# The stability certificate: a polar leg. Due north at 600 m/s from 84 deg, the conditions
# (2.19) fail beyond about 85.4 deg (Delta first: f1 = (v_N/R) tan(phi) grows); then back
# south, where f1 < 0 and they hold again.
name: cert-polar
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 0.5, beta_deg: 0, gamma_deg: 0, delta_deg: 0}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
stability:  {s: 4.0e-5, phi_max_deg: 85, vn_max: 600, ve_max: 600}
vehicle:
  start: {lat_deg: 84.0, lon_deg: 20}
  legs:
    - {duration: 400, speed: 600, course_deg: 0}
    - {duration: 200, speed: 600, course_deg: 180}
cosim: {dt: 0.5, duration: 600, pace: fast, peer_timeout: 20}
