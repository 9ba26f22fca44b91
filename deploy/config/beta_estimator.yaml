# phri-beta-estimator: TRAJECTORY + INTERACTION → BETA_ESTIMATE. Paths relative to this file.
channel_prefix: ""
task: ../tasks/default.yaml        # robot, features, deformation window and gain
inference: inference.yaml          # β̂ variant, u* solver, relevance model
known: [table]                     # the robot's hypothesis space (task 1 and 4 of the paper)
remembered_plans: 8                # a push may refer to a plan that was just replaced
deformation_mu: 0.01              # the simulator's torque sign (+ pushes toward +q); Kinova data: -0.01
