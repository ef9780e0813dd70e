# A ship's manoeuvres (issue 15): settle on 000 deg at 10 m/s, a 180-degree turn to starboard
# at 3 deg/s, on south, a rapid change of speed (10 -> 2 m/s at 0.2 m/s^2), then a slow turn
# while speeding up again. Legs that omit speed or course start as the previous leg ended.
name: ship-manoeuvres
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 0, beta_deg: 0, gamma_deg: 0, delta_deg: 0}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
vehicle:
  start: {lat_deg: 55, lon_deg: 10}
  legs:
    - {duration: 300, speed: 10, course_deg: 0}
    - {duration: 60, turn_rate_deg_s: 3}              # 000 -> 180 deg
    - {duration: 240}
    - {duration: 40, acceleration: -0.2}              # 10 -> 2 m/s
    - {duration: 200}
    - {duration: 360, turn_rate_deg_s: -0.25, acceleration: 0.025}   # 180 -> 090 deg, 2 -> 11 m/s
cosim: {dt: 0.1, duration: 1200, pace: fast}
