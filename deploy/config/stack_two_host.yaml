# The simulation split over two hosts on one network (ttl=1: one hop). On each host:
#   phri-launch --stack deploy/config/stack_two_host.yaml --host robot   # the arm's computer
#   phri-launch --stack deploy/config/stack_two_host.yaml --host brain   # the inference computer
lcm_url: udpm://239.255.76.67:7667?ttl=1
restart: {initial_backoff: 0.5, max_backoff: 8, stable_after: 10, max_restarts: 20, stop_grace: 5}
services:
  - {exec: phri-arm-sim, config: arm_sim.yaml, host: robot}
  - {exec: phri-torque-monitor, config: torque_monitor.yaml, host: robot}
  - {exec: phri-human-sim, config: human_sim.yaml, host: robot}
  - {exec: phri-beta-estimator, config: beta_estimator.yaml, host: brain}
  - {exec: phri-theta-learner, config: theta_learner.yaml, host: brain}
  - {exec: phri-planner, config: planner.yaml, host: brain}
