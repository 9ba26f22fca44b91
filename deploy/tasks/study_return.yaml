# The way back of the user study's carry (study.yaml): from its goal to its start, in the same
# workcell and posture. `phri task --task deploy/tasks/study_return.yaml` sends a running robot
# back; only goal, duration and waypoint_spacing travel on TASK (the robot, scene and features
# are the services' own, and the same as here).
# Paths are relative to this file.
robot: ../robots/j2s7s300.urdf
scene: ../scenes/table.yaml

# Features are measured at the link-7 origin, as in the authors' code.
feature_frame:
  link: j2s7s300_link_7
  offset: {xyz: [0, 0, 0], rpy: [0, 0, 0]}

features:
  - {name: efficiency}
  - {name: table}
  - {name: cup, offset: 1.5}
  - {name: laptop, object: laptop, radius: 0.4, subdivisions: 4}
  - {name: human, object: human, radius: 0.7, subdivisions: 4}
  - {name: origin}

start: [3.6792, 1.7733, 3.3510, 2.0019, 3.8781, 4.2953, 5.6200]
goal: [1.8186, 2.6459, 3.2079, 1.7767, 3.9130, 3.7856, 3.9270]
duration: 20.0          # s
waypoint_spacing: 0.5   # s, 41 waypoints

# ξ_H = ξ_R + μ·A⁻¹·U_H over the n waypoints after the push (Kinova torque sign: μ < 0).
deformation: {window: 5, mu: -0.01}
