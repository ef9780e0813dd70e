# Integration tests: the section-3 single-rotor corrected gyroscope on a ship voyage,
# with another communication step (0.2 s).
name: single-rotor-short
gyrosphere: {model: single_rotor, B: 0.5, initial: {alpha_deg: 2.0, beta_deg: 0}}
correction: {law: single_rotor, K: 3.6, mu: 0.005, sigma: 0.04}
vehicle:
  start: {lat_deg: 40.0, lon_deg: 10.0}
  legs:
    - {duration: 60, speed: 10, course_deg: 45}
    - {duration: 60, speed: 12, course_deg: 90}
    - {duration: 120, speed: 8, course_deg: 200}
cosim: {dt: 0.2, duration: 240, pace: fast, peer_timeout: 20}
