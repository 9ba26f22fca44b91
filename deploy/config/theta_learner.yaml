# phri-theta-learner: BETA_ESTIMATE → THETA. Paths relative to this file.
channel_prefix: ""
inference: inference.yaml          # learning gains; `method` below overrides its method
method: adaptive                   # adaptive (eq. 13) or fixed (eq. 14); docs/reference.md
# relevance_mode: sequential       # optional: overrides inference.yaml's relevance.mode
known: [table]                     # learned features, in THETA's order
initial_theta: [0.0]
state_file: phri-theta-state.json  # θ̂ persisted here (beside this file)
republish_period: 1.0              # s between THETA republishes when nothing changed
