# A recorded track (issue 15): the NMEA 0183 log tracks/voyage.nmea (RMC, VHW speed log, GSV),
# played onto the run's steps; the run lasts as long as the track (duration: auto). The log was
# written by tracks/make_nmea.py from ship-manoeuvres.yaml's motion (README: "Manoeuvres and
# recorded tracks").
name: nmea-voyage
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,
             initial: {alpha_deg: 0.5, beta_deg: 0, gamma_deg: 0, delta_deg: 0}}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
vehicle:    {nmea: tracks/voyage.nmea, max_gap: 10}
cosim:      {dt: 0.1, duration: auto, pace: fast}
