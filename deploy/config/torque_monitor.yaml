# phri-torque-monitor: ARM_STATUS → INTERACTION. Works with the simulator and with hardware.
channel_prefix: ""
thresholds: [4, 5, 3, 4, 1.5, 1.5, 1.5]  # N·m per joint (the authors' values, docs/reference.md)
bias: measure          # or a list of N·m: "measure" averages the first still samples
bias_samples: 50       # samples averaged (0.5 s at 100 Hz)
still_velocity: 0.02   # rad/s: every |q̇| below this counts as still
start_samples: 1       # consecutive samples above threshold that start a push
end_samples: 10        # consecutive samples below release that end it (0.1 s)
release_fraction: 0.6  # hysteresis: release below 0.6 × threshold
