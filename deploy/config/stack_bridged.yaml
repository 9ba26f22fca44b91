# The simulation on two LCM buses joined only by phri-lcm-bridge: the arm and its torque
# monitor on the robot's bus, the person, β-estimator, θ-learner and planner on the other.
# Every message between them crosses the bridge (and whatever faults its config adds). On the
# robot's side (the bridge runs there, beside the arm):
#   phri-launch --stack deploy/config/stack_bridged.yaml --host robot --lcm-url ROBOT_URL \
#     --set phri-lcm-bridge:remote_url=BRAIN_URL
#   phri-launch --stack deploy/config/stack_bridged.yaml --host brain --lcm-url BRAIN_URL
lcm_url: udpm://239.255.76.67:7667?ttl=0
restart: {initial_backoff: 0.5, max_backoff: 8, stable_after: 10, max_restarts: 20, stop_grace: 5}
services:
  - {exec: phri-arm-sim, config: arm_sim.yaml, host: robot}
  - {exec: phri-torque-monitor, config: torque_monitor.yaml, host: robot}
  - {exec: phri-lcm-bridge, config: lcm_bridge.yaml, host: robot}
  - {exec: phri-human-sim, config: human_sim.yaml, host: brain}
  - {exec: phri-beta-estimator, config: beta_estimator.yaml, host: brain}
  - {exec: phri-theta-learner, config: theta_learner.yaml, host: brain}
  - {exec: phri-planner, config: planner.yaml, host: brain}
