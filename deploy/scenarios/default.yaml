# The default run of deploy/run.sh: a 15-minute aircraft flight with manoeuvres, from
# 55 deg N, with a 1 deg initial heading error of the gyrosphere. Climb-out north at
# 250 m/s, a turn to the east in 30-deg steps while accelerating, a 600 m/s leg east,
# a turn south, a 600 m/s leg south, a turn through south-west to north-west, a 600 m/s
# leg north-west and a slower leg north-north-west. Speeds and latitudes stay inside the
# paper's box (|v_N|, |v_E| <= 600 m/s, |phi| <= 85 deg); the latitude stays near 55 deg.
# The section-4 gyrosphere and correction constants (see paper-example.yaml).
name: default-flight
earth:      {rotation_rate: 7.292115e-5, radius: 6.371e6}
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 1.0, beta_deg: 0, gamma_deg: 0, delta_deg: 0}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
vehicle:
  start: {lat_deg: 55.0, lon_deg: 37.0}
  legs:
    - {duration: 120, speed: 250, course_deg: 0}     # climb-out north
    - {duration: 30,  speed: 350, course_deg: 30}    # turning right, accelerating
    - {duration: 30,  speed: 450, course_deg: 60}
    - {duration: 240, speed: 600, course_deg: 90}    # fast leg east
    - {duration: 30,  speed: 600, course_deg: 135}   # turning south
    - {duration: 150, speed: 600, course_deg: 180}   # fast leg south
    - {duration: 30,  speed: 500, course_deg: 225}   # turning through south-west
    - {duration: 30,  speed: 500, course_deg: 270}
    - {duration: 180, speed: 600, course_deg: 315}   # fast leg north-west
    - {duration: 60,  speed: 400, course_deg: 340}   # slowing, north-north-west
cosim:      {dt: 0.1, duration: 900, pace: fast, peer_timeout: 30, liveliness_timeout: 5}
