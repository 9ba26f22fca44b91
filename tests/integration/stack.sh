# Sourced by the multi-process tests that run the θ-learner or the whole graph.

# write_learner_config WORK SOURCE writes WORK/theta_learner.yaml: deploy/config's, with its
# state file in WORK.
write_learner_config() {
  local work=$1 cfg=$2/deploy/config
  sed "s|^state_file:.*|state_file: $work/theta.json|; s|^inference: .*|inference: $cfg/inference.yaml|" \
    "$cfg/theta_learner.yaml" > "$work/theta_learner.yaml"
}

# write_stack WORK SOURCE STACK URL writes WORK/stack.yaml: deploy/config/STACK with every
# config taken from deploy/config, except the θ-learner's and the planner's, whose state files
# go into WORK (and the planner plans deploy/tasks/default.yaml), on LCM URL.
write_stack() {
  local work=$1 source=$2 stack=$3 url=$4
  local cfg=$source/deploy/config
  write_learner_config "$work" "$source"
  sed "s|^state_file:.*|state_file: $work/planner.json|; s|^task: .*|task: $source/deploy/tasks/default.yaml|" \
    "$cfg/planner.yaml" > "$work/planner.yaml"
  # the learner and planner configs point into WORK (`t` then skips the line), the rest into deploy/config
  sed "s#config: \(theta_learner\|planner\)\.yaml#config: $work/\1.yaml#; t; s#config: \([a-z_]*\.yaml\)#config: $cfg/\1#" \
    "$cfg/$stack" | sed "s|^lcm_url:.*|lcm_url: $url|" > "$work/stack.yaml"
}
