# How large does the heading error get over the speed-log errors we expect, at which
# latitudes? 5 biases x 8 start latitudes = 40 three-hour voyages (108,000 steps each).
#   deploy/campaign.sh deploy/campaigns/speed-log-bias.yaml --concurrency 2
name: speed-log-bias
scenario: ship-voyage-3h.yaml          # relative to this file
mode: distributed                      # the four services per point; "local": gyro-sim
design: grid
parameters:
  vehicle.instruments.speed_bias: {values: [-0.5, -0.25, 0, 0.25, 0.5]}   # m/s
  vehicle.start.lat_deg:          {linspace: [0, 70, 8]}                   # 0, 10, ..., 70 deg
metrics:
  max_abs_alpha_after_1h: {column: alpha, reduce: max_abs, from: 3600}     # rad
  rms_alpha_last_hour:    {column: alpha, reduce: rms, from: 7200}         # rad
  final_beta:             {column: beta, reduce: final}                    # rad
