# Section 4 of Roitenberg (1965): K/H = 3.6 1/s, mu = 0.005, H/Xi = 1 (eps = 45 deg),
# kappa/Xi = 0.0016 1/s, sigma = 0.04, s = 4e-5 1/s. With H = 1: B = 1/sqrt(2), Xi = 1.
name: paper-example
earth:      {rotation_rate: 7.292115e-5, radius: 6.371e6}
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 1.0, beta_deg: 0, gamma_deg: 0, delta_deg: 0}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
stability:  {s: 4.0e-5, phi_max_deg: 85, vn_max: 600, ve_max: 600}
vehicle:    {start: {lat_deg: 30, lon_deg: 0},
             legs: [{duration: 300, speed: 250, course_deg: 0}, {duration: 600, speed: 600, course_deg: 135}]}
cosim:      {dt: 0.1, duration: 900, pace: fast}
