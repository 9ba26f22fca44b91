// Loads the installed JACO model and task, reads an LCM type header, prints link 7's height.
#include <iostream>
#include <phri/arm_status_t.hpp>

#include "io/task_file.hpp"
#include "robot/forward_kinematics.hpp"

int main() {
  const phri::Task task = phri::loadTask(PHRI_DATA_DIR "/tasks/default.yaml");
  phri::ForwardKinematics fk(*task.robot);
  fk.update(task.start);
  phri::arm_status_t status;
  status.num_joints = task.robot->dof();
  std::cout << "dof " << status.num_joints << " z "
            << fk.linkPose(task.robot->linkIndex("j2s7s300_link_7")).translation().z() << "\n";
  return 0;
}
