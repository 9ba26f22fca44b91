# The physical half of the loop in simulation: which processes run, with which config.
# (The planner, β-estimator and θ-learner join on the same bus with their own configs.)
lcm_url: udpm://239.255.76.67:7667?ttl=0
services:
  - {exec: phri-arm-sim, config: arm_sim.yaml}          # the arm (Bullet)
  - {exec: phri-torque-monitor, config: torque_monitor.yaml}
  - {exec: phri-human-sim, config: human_sim.yaml}      # the person (sim only)
