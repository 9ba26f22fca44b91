# EXAMPLE: the whole system on a real JACO2, split over two hosts (docs/hardware.md):
#   phri-launch --stack deploy/config/stack_hardware.example.yaml --host robot   # the arm's computer
#   phri-launch --stack deploy/config/stack_hardware.example.yaml --host brain   # the other computer
# The hardware driver (a DriverCore backend for the Kinova SDK, docs/hardware.md; phri does not
# ship one) takes the simulator's place, and there is no simulated person: a real person
# pushes. Every other service and config is the one of stack_sim.yaml. integration.hardware_stack
# plays this file with phri-arm-sim (arm_sim.yaml) in the driver's line, a change of config only.
lcm_url: udpm://239.255.76.67:7667?ttl=1   # ttl=1: one hop, robot ↔ brain
restart: {initial_backoff: 0.5, max_backoff: 8, stable_after: 10, max_restarts: 20, stop_grace: 5}
services:
  - {exec: phri-arm-kinova, config: arm_kinova.example.yaml, host: robot}   # the hardware driver
  - {exec: phri-torque-monitor, config: torque_monitor.yaml, host: robot}
  - {exec: phri-beta-estimator, config: beta_estimator.yaml, host: brain}
  - {exec: phri-theta-learner, config: theta_learner.yaml, host: brain}
  - {exec: phri-planner, config: planner.yaml, host: brain}
