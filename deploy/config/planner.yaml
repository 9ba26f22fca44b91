# phri-planner: ARM_STATUS + THETA → TRAJECTORY. Paths relative to this file.
channel_prefix: ""
task: ../tasks/default.yaml     # robot, scene, features, goal; its `planner:` section tunes the SQP
initial_theta: {efficiency: 1.0}  # weights before any THETA (features not named: 0)
start_delay: 1.0                # s of arm time before the first plan: the torque monitor measures its bias while the arm is still
replan_lookahead: 1.0           # s of the tracked plan kept before a replan takes over
state_file: phri-planner-state.json  # last plan and its θ̂ (relative to the working directory): a restarted planner carries on with it
