// Loads the installed JACO model and task, reads an LCM type header, prints link 7's height;
// and shows that linking phri::common leaves Ipopt's own task timing (CPU time) in place.
#include <coin/IpUtils.hpp>

#include <chrono>
#include <iostream>
#include <thread>
#include <phri/arm_status_t.hpp>

#include <phri/robot/forward_kinematics.hpp>
#include <phri/task/task_file.hpp>

int main() {
  const phri::Task task = phri::loadTask(PHRI_DATA_DIR "/tasks/default.yaml");
  phri::ForwardKinematics fk(*task.robot);
  fk.update(task.start);
  phri::arm_status_t status;
  status.num_joints = task.robot->dof();
  std::cout << "dof " << status.num_joints << " z "
            << fk.linkPose(task.robot->linkIndex("j2s7s300_link_7")).translation().z() << "\n";
  // Ipopt's CpuTime is process CPU time: it barely moves while the program sleeps (phri's own
  // executables replace it with a wall clock, which would move by the 0.3 s).
  const double before = Ipopt::CpuTime();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::cout << "ipopt_cpu_time_while_sleeping " << Ipopt::CpuTime() - before << "\n";
  return 0;
}
