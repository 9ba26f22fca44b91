# The user study's task (study.yaml) with the cup's tilt in its smooth form, φ = 1 − R₂₀, instead
# of the authors' pitch(link 7) + 1.5. Both have their minimum at the same posture, and their
# gradients point the same way. The pitch's minimum is a kink: a correction that carries the cup
# past upright raises Φ by as much as it overshoots, and the learner reads that as a wish to
# tilt the cup (docs/results.md, "The cup's fold"). The
# authors' recorded ΔΦ are reproduced with study.yaml only; the relevance model, the gains and
# the people were fitted or checked there.
#   phri experiment online --task deploy/tasks/study_upright_cup.yaml --out DIR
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
  - {name: cup, form: upright}
  - {name: laptop, object: laptop, radius: 0.4, subdivisions: 4}
  - {name: human, object: human, radius: 0.7, subdivisions: 4}
  - {name: origin}

start: [1.8186, 2.6459, 3.2079, 1.7767, 3.9130, 3.7856, 3.9270]
goal: [3.6792, 1.7733, 3.3510, 2.0019, 3.8781, 4.2953, 5.6200]
duration: 20.0          # s
waypoint_spacing: 0.5   # s, 41 waypoints

# ξ_H = ξ_R + μ·A⁻¹·U_H over the n waypoints after the push (Kinova torque sign: μ < 0).
deformation: {window: 5, mu: -0.01}
