# The paper's task as its user study ran it: the same "pick_basic" → "place_lower" carry as
# default.yaml, but in the arm posture of the study's recorded plans (shared/data/authors-pilot:
# every recorded plan starts here; most end here). It differs from the authors' code constants
# of default.yaml by π on joint 3 (link 7 starts at (−0.114, −0.578, 0.565)) and has joint 7 at
# 5π/4. The posture matters for the misspecification experiments: here a
# downward push barely changes the cup's pitch (β̂_cup ≈ 0.05, as in the real table pushes),
# while from default.yaml's start it does (β̂_cup ≈ 1, a relevant-looking push).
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

start: [1.8186, 2.6459, 3.2079, 1.7767, 3.9130, 3.7856, 3.9270]
goal: [3.6792, 1.7733, 3.3510, 2.0019, 3.8781, 4.2953, 5.6200]
duration: 20.0          # s
waypoint_spacing: 0.5   # s, 41 waypoints

# ξ_H = ξ_R + μ·A⁻¹·U_H over the n waypoints after the push (Kinova torque sign: μ < 0).
deformation: {window: 5, mu: -0.01}
