# The authors' lab scene (docs/reference.md), world frame = robot base frame, metres.
# Objects with collision: true are obstacles for the planner; the others are points of interest
# that features refer to by name.
objects:
  - name: table
    shape: box
    half_extents: [0.8125, 0.4064, 0.0127]
    pose: {xyz: [-0.4064, 0.0, -0.1143], rpy: [0.0, 0.0, 1.5707963267948966]}
    collision: true
  - name: mount
    shape: box
    half_extents: [0.1524, 0.4064, 0.0508]   # 0.3048 × 0.8128 × 0.1016 m, top at z = 0
    pose: {xyz: [0.0, 0.0, -0.0508]}
    collision: true
  - name: laptop
    shape: box
    half_extents: [0.17, 0.12, 0.01]          # a closed 13" laptop lying on the table
    pose: {xyz: [-0.7929, -0.1, -0.0916]}
    collision: true
  - name: human
    shape: cylinder
    radius: 0.2
    length: 1.8
    pose: {xyz: [0.0, -0.4, 0.0]}            # features use the xy of this point
    collision: false                         # the person reaches in to push the arm
