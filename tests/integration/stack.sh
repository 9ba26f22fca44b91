# Sourced by the multi-process tests that run the whole graph under phri-launch.

# state_sets WORK sets the array `state_sets`: phri-launch --set arguments that put the
# θ-learner's and the planner's state files into WORK (deploy/config's own would be shared by
# every run, and carry a plan or θ̂ from one run into the next).
state_sets() {
  state_sets=(--set "phri-theta-learner:state_file=$1/theta.json" --set "phri-planner:state_file=$1/planner.json")
}

# study_sets WORK TASK PRESET KNOWN [START] sets the array `study_sets`: phri-launch --set
# arguments for the whole graph in TASK's posture (the arm starts at its start, or at START, a
# joint list), the simulated person's PRESET (deploy/config/human_sim.yaml), the robot learning
# KNOWN (e.g. table, or cup,table), state files in WORK and quick restarts.
study_sets() {
  local task=$2 preset=$3 known=$4 start=${5:-}
  [[ -n $start ]] || start=$(sed -n 's/^start: *//p' "$task")
  state_sets "$1"
  study_sets=("${state_sets[@]}" --set "phri-arm-sim:initial_q=$start" --set "phri-human-sim:preset=$preset"
    --set "phri-human-sim:task=$task" --set "phri-beta-estimator:known=[$known]" --set "phri-beta-estimator:task=$task"
    --set "phri-theta-learner:known=[$known]" --set "phri-planner:task=$task" --set restart.initial_backoff=0.2)
}
