# phri-viz: a 3-D web view of the running system (docs/viz.md). Open http://127.0.0.1:8080/.
task: ../tasks/study.yaml   # its robot (URDF), scene and feature frame are what the page draws
channel_prefix: ""
# Loopback only. Any other address (0.0.0.0, a LAN address) shows the robot's state — its pose,
# plans, the person's pushes — to anyone who can reach the port: set it only on a trusted network.
bind_address: 127.0.0.1
port: 8080
arm_status_hz: 30     # ARM_STATUS to the page at most this often (≤ 30); the latest always gets out
queue_frames: 256     # per page; a slow page loses its oldest frames and is sent a fresh snapshot
# idle: phri-viz runs only on CPU time nothing else wants (SCHED_IDLE), so on a machine it shares
# with the services it yields to them; normal: the scheduler's default.
cpu_priority: idle
web_root: ""          # the built page; empty: the build tree's (build/viz/web/dist), else the installed one
view:
  executed_spacing: 0.05      # s of arm time between points of the executed path
  max_executed_points: 20000
  plan_spacing: 0.1           # s between points of the plan's feature-frame path
  max_history: 2000           # θ̂ changes, estimates and pushes a newly opened page gets
