# The stability certificate: |v_E| beyond the limit. On the equator the conditions hold up
# to v_E of about 5652 m/s (Delta* fails beyond: F3 = (H/Xi)(U cos(phi) + v_E/R)); a leg
# at 6000 m/s east between two at 5000 m/s is the one interval outside.
name: cert-fast-east
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 0.5, beta_deg: 0, gamma_deg: 0, delta_deg: 0}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
stability:  {s: 4.0e-5, phi_max_deg: 85, vn_max: 600, ve_max: 600}
vehicle:
  start: {lat_deg: 0.0, lon_deg: 0}
  legs:
    - {duration: 100, speed: 5000, course_deg: 90}
    - {duration: 100, speed: 6000, course_deg: 90}
    - {duration: 100, speed: 5000, course_deg: 90}
cosim: {dt: 0.5, duration: 300, pace: fast, peer_timeout: 20}
