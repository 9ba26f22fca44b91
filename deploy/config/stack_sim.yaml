# The whole system in simulation on one host: which processes run, with which config.
# phri-launch --stack deploy/config/stack_sim.yaml starts them and restarts crashed ones.
lcm_url: udpm://239.255.76.67:7667?ttl=0
restart: {initial_backoff: 0.5, max_backoff: 8, stable_after: 10, max_restarts: 20, stop_grace: 5}
services:
  - {exec: phri-arm-sim, config: arm_sim.yaml}          # the arm (Bullet)
  - {exec: phri-torque-monitor, config: torque_monitor.yaml}
  - {exec: phri-human-sim, config: human_sim.yaml}      # the person (sim only)
  - {exec: phri-beta-estimator, config: beta_estimator.yaml}
  - {exec: phri-theta-learner, config: theta_learner.yaml}
  - {exec: phri-planner, config: planner.yaml}
