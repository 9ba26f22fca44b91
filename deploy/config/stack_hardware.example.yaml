# EXAMPLE, not runnable: the same system on a real JACO2. Only the arm driver changes (a
# hardware driver written against docs/driver-contract.md; phri does not ship one) and the
# simulated person goes: a real person pushes the arm. Every other service and config is the
# one of stack_sim.yaml, unchanged.
lcm_url: udpm://239.255.76.67:7667?ttl=1   # ttl=1: the driver may run on the robot's host
services:
  - {exec: phri-arm-kinova, config: arm_kinova.example.yaml, host: jaco-nuc}   # to be written
  - {exec: phri-torque-monitor, config: torque_monitor.yaml}
