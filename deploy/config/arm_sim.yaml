# phri-arm-sim: the Bullet simulation of the JACO, speaking the arm-driver contract of
# docs/driver-contract.md. Paths are relative to this file. Units: SI, radians.
robot: ../robots/j2s7s300.urdf
initial_q: [1.8186, 2.6459, 0.0663, 1.7767, 3.9130, 3.7856, 5.4245]  # the task's start

# realtime: paced to the wall clock, utime = wall clock. lockstep: as fast as the CPU allows,
# utime = simulated time from 0 (start the other services on the same bus; they follow utime).
clock: realtime
time_scale: 1.0       # realtime clock: sim s per wall s (2 = twice as fast; scale watchdog_timeout with it)
run_for: 0            # sim s before exiting; 0 = until SIGINT/SIGTERM
physics_rate: 1000    # Hz, fixed step
status_rate: 100      # Hz, ARM_STATUS (the JACO's rate)
# auth_key_file: command.key  # set: execute only signed plans and ESTOP releases (docs/security.md)
# auth_max_age: 2.0           # s a signed command's utime may differ from the arm's clock
# state_file: arm_sim_state.json  # set: a restarted simulator resumes where the arm was, its clock going on
channel_prefix: ""
gravity: [0, 0, -9.81]

joints:               # what the simulated arm loses; omit a list to use the URDF's <dynamics>
  damping: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]   # N·m·s/rad
  friction: [0, 0, 0, 0, 0, 0, 0]                # N·m, Coulomb, smoothed as f·tanh(q̇/ε)
  friction_smoothing: 0.05                        # ε, rad/s
  limits: true                                    # URDF position limits as Bullet constraints

control:              # joint impedance + gravity compensation (RNEA)
  stiffness: [120, 120, 120, 120, 30, 30, 30]     # N·m/rad
  damping: [8, 8, 8, 8, 0.6, 0.6, 0.6]            # N·m·s/rad
  gravity_compensation: true
  damping_feedforward: true
  acceleration_feedforward_window: 0.05  # s: M(q)·q̈ of the plan, averaged over this window (0: off)
  stable_pd: true     # implicit damper (Tan et al. 2011): stable near aligned-axis poses at 1 kHz

safety:
  max_start_deviation: 0.1   # rad: a plan must start (at "now") this close to the arm
  max_start_delay: 5.0       # s a plan may start in the future
  limit_margin: 0.0          # rad a plan keeps inside the position limits
  velocity_scale: 1.0        # plan speed ≤ scale × URDF velocity limit (≤ 1); faster plans are refused
  velocity_governor: 0.999   # commanded next-step speed ≤ this × URDF velocity limit (0 = off)
  watchdog_timeout: 3.0      # s without TRAJECTORY or commander HEARTBEAT before holding (command expiry); 0 = off
  velocity_brake: 2.0        # extra damping (× control.damping) on speed above the limit
  overspeed_stop: 1.5        # × URDF velocity limit: a joint this fast for overspeed_time latches the e-stop (a push beyond the effort limits); 0 = off
  overspeed_time: 0.01       # s: shorter spikes (an arm let go far from its set point, up to 6 ms) do not count
  start_guard: 0.5           # s after the first status during which every plan is refused; 0 = off
  max_plan_age: 2.0          # s: a plan whose start_utime is older than this on arrival is stale; 0 = off
  commander: phri-planner    # whose HEARTBEAT feeds the watchdog

sensor:               # tau_external = Jᵀw + bias + N(0, noise²), seeded
  noise: [0.5, 0.5, 0.4, 0.4, 0.2, 0.2, 0.2]     # N·m
  bias: [0, 0, 0, 0, 0, 0, 0]                    # N·m
  measured_noise: [0, 0, 0, 0, 0, 0, 0]          # N·m on tau_measured
  seed: 1
