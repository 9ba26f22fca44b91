# EXAMPLE for a hardware driver (phri-arm-kinova, not part of phri): what it needs to keep the
# arm-driver contract of docs/driver-contract.md on a Kinova JACO2 7-DOF (j2s7s300).
robot: ../robots/j2s7s300.urdf   # the same URDF as the simulator and the planner
status_rate: 100                 # Hz: the JACO2's torque/angle feedback rate
channel_prefix: ""
commander: phri-planner          # whose HEARTBEAT feeds the watchdog
kinova:
  connection: usb                # Kinova SDK (JACO2 API) over USB
  control: torque                # torque (the SDK's gravity compensation off) or velocity (docs/hardware.md)
# Conventions the driver converts to (docs/reference.md):
angle_offset: [0, 0, 3.141592653589793, 0, 0, 0, 0]   # q = Kinova angle (rad) + offset
external_torque_sign: -1         # Kinova's sign is opposite (the authors' data needs mu < 0); + must mean "pushed toward +q"
# Same control and safety settings as deploy/config/arm_sim.yaml, so behaviour matches:
control:
  stiffness: [120, 120, 120, 120, 30, 30, 30]
  damping: [8, 8, 8, 8, 0.6, 0.6, 0.6]
safety:
  max_start_deviation: 0.1
  max_start_delay: 5.0
  velocity_scale: 1.0
  velocity_governor: 0.999
  watchdog_timeout: 3.0
  overspeed_stop: 1.5
  overspeed_time: 0.01
  start_guard: 0.5
  max_plan_age: 2.0
# The driver is DriverCore (common/driver/driver_core.hpp) over a Kinova backend: these keys
# are those of arm_sim.yaml's control/safety sections, read the same way. On hardware the stable
# PD is off (docs/hardware.md, torque mode).
stable_pd: false
