# phri-human-sim: a simulated person with a hidden objective θ* who pushes the simulated arm.
task: ../tasks/default.yaml   # features (and the scene they refer to) the person judges with

# The paper's four tasks (Bobu et al. 2018, docs/reference.md; docs/results.md). The person always
# corrects one feature; whether that is relevant depends on what the robot knows, which is
# the learner's config: robot_knows is logged so runs can be matched.
preset: table_relevant
presets:
  table_relevant:   {theta_star: {table: 1.0}, acceptable_cost: 0.3, robot_knows: [efficiency, table]}
  table_irrelevant: {theta_star: {table: 1.0}, acceptable_cost: 0.3, robot_knows: [efficiency, cup]}
  cup_relevant:     {theta_star: {cup: 1.0}, acceptable_cost: 0.1, robot_knows: [efficiency, cup]}
  cup_irrelevant:   {theta_star: {cup: 1.0}, acceptable_cost: 0.1, robot_knows: [efficiency, table]}
# theta_star: {human: 1.0}   # top-level keys override the preset (e.g. a feature the robot lacks)
# acceptable_cost: 0.05

# How the person pushes: "calibrated" draws every push from a population fitted to real people
# (people.yaml, made by `phri calibrate-people` from recorded pushes; docs/results.md,
# "Calibrated people"); "wrench" is the first model, kept for comparison (the keys from
# push_duration to max_pushes_per_plan below apply to it only).
person_model: calibrated
people: people.yaml
deformation_mu: 0.01  # the β-estimator's μ (this simulator's torque sign): the person aims through it
# calibrated: false = the fitted stop probability alone ends the pushes (the pilot's people went on
# correcting after the robot had learned; docs/results.md, "When people stop"); true = they also
# stop, or never start, while the motion is within acceptable_cost, as the wrench person does.
stops_when_content: false

lookahead: 2.0        # s of the published plan the person watches ahead
lookahead_step: 0.25  # s
push_duration: 1.0    # s, force F·sin²(πt/T)
force: 15.0           # N, peak
lever: 0.25           # m: torque = force × lever for orientation wishes (≈ 4 N·m)
skill: 0.9            # 1 = always the best direction; direction noise std = 1 − skill
magnitude_noise: 0.1  # relative std of the peak force
cooldown: 3.0         # s after letting go
max_pushes_per_plan: 3
link: j2s7s300_end_effector
point: [0, 0, 0]      # m in that link
wrench_hold: 0.05     # s each HUMAN_WRENCH lasts unless the next replaces it
seed: 1
channel_prefix: ""
