# An aircraft flight with manoeuvres up to 79.5 deg latitude and 600 m/s, from a zero initial
# state: the corrected compass must stay at the equilibrium (1.6).
name: aircraft-high-latitude
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 0, beta_deg: 0, gamma_deg: 0, delta_deg: 0}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
stability:  {s: 4.0e-5, phi_max_deg: 85, vn_max: 600, ve_max: 600}
vehicle:
  start: {lat_deg: 71, lon_deg: 20}
  legs:
    - {duration: 300,  speed: 250, course_deg: 0}     # climb-out
    - {duration: 1500, speed: 600, course_deg: 15}    # cruise north to 79.5 deg
    - {duration: 600,  speed: 600, course_deg: 90}    # turn east along the parallel
    - {duration: 300,  speed: 400, course_deg: 180}   # reversal
    - {duration: 600,  speed: 600, course_deg: 225}   # south-west
    - {duration: 300,  speed: 300, course_deg: 300}   # let-down
cosim: {dt: 0.1, duration: 3600, pace: fast}
