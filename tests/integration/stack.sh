# Sourced by the multi-process tests that run the whole graph under phri-launch.

# state_sets WORK sets the array `state_sets`: phri-launch --set arguments that put the
# θ-learner's and the planner's state files into WORK (deploy/config's own would be shared by
# every run, and carry a plan or θ̂ from one run into the next).
state_sets() {
  state_sets=(--set "phri-theta-learner:state_file=$1/theta.json" --set "phri-planner:state_file=$1/planner.json")
}
