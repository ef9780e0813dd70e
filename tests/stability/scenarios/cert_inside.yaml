# The stability certificate: a flight that stays inside section 4's box (|phi| <= 85 deg,
# |v_N|, |v_E| <= 600 m/s) at every step: north to 84.6 deg, east, then south-west.
name: cert-inside
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 0.5, beta_deg: 0, gamma_deg: 0, delta_deg: 0}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
stability:  {s: 4.0e-5, phi_max_deg: 85, vn_max: 600, ve_max: 600}
vehicle:
  start: {lat_deg: 83.0, lon_deg: 20}
  legs:
    - {duration: 300, speed: 600, course_deg: 10}
    - {duration: 100, speed: 600, course_deg: 90}
    - {duration: 200, speed: 500, course_deg: 225}
cosim: {dt: 0.5, duration: 600, pace: fast, peer_timeout: 20}
