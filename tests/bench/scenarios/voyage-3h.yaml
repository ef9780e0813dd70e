# The benchmark's long run: a 3-hour ship voyage at dt = 0.1 s, i.e. 108,000 lockstep
# steps, from 40 deg N with a 0.5 deg initial heading error. A box with cut corners
# (north, east, south, west, then north-west), 8-12 m/s. Every leg is a whole number of
# steps and the legs cover the run exactly. deploy/bench.sh --steps N repeats the legs
# as often as needed and sets cosim.duration to N steps (the box keeps the latitude near
# 40 deg however often it is flown).
name: bench-voyage
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 0.5, beta_deg: 0, gamma_deg: 0, delta_deg: 0}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
vehicle:
  start: {lat_deg: 40, lon_deg: -10}
  legs:
    - {duration: 1800, speed: 10, course_deg: 0}
    - {duration: 600,  speed: 12, course_deg: 45}
    - {duration: 1800, speed: 12, course_deg: 90}
    - {duration: 600,  speed: 10, course_deg: 135}
    - {duration: 1800, speed: 10, course_deg: 180}
    - {duration: 600,  speed: 12, course_deg: 225}
    - {duration: 1800, speed: 12, course_deg: 270}
    - {duration: 1800, speed: 8,  course_deg: 315}
cosim: {dt: 0.1, duration: 10800, pace: fast, peer_timeout: 30, liveliness_timeout: 5}
