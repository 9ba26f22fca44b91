# phri-lcm-bridge: relays LCM channels between two URLs — two networks (a robot's and an
# office's), or two buses on one machine to test the graph over a bad link. Each direction
# relays the channels it names (regular expressions) and adds its own faults; with none it is
# a plain relay. docs/services.md, "phri-lcm-bridge".
#   phri-lcm-bridge --config deploy/config/lcm_bridge.yaml --lcm-url URL_A --remote-url URL_B
local_url: udpm://239.255.76.67:7667?ttl=0
remote_url: udpm://239.255.76.68:7668?ttl=0
seed: 1              # the faults are drawn from this (to_remote: seed, to_local: seed + 1)
stats_period: 10     # s between the log lines counting what each direction did
to_remote:
  channels: [".*"]     # regular expressions of the channels relayed this way
  faults_on: []        # the channels the faults below apply to ([]: all relayed); others cross untouched
  log_lost: []         # channels whose every lost message is logged, e.g. [TRAJECTORY, THETA]
  drop: 0.0            # P(a message is lost), independently
  burst_period: 0.0    # s between bursts of total loss (0: none)
  burst_duration: 0.0  # s each burst lasts
  delay: 0.0           # s added to every message
  duplicate: 0.0       # P(a message arrives twice)
  duplicate_gap: 0.005 # s between a message and its copy
  reorder: 0.0         # P(a message is held back, so later ones overtake it)
  reorder_delay: 0.05  # s it is held back
to_local:
  channels: [".*"]
  faults_on: []
  log_lost: []
  drop: 0.0
  burst_period: 0.0
  burst_duration: 0.0
  delay: 0.0
  duplicate: 0.0
  duplicate_gap: 0.005
  reorder: 0.0
  reorder_delay: 0.05
