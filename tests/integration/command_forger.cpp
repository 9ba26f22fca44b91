// Test helper for command_auth.sh: an intruder on the arm's bus. Waits for a genuine signed
// TRAJECTORY (and its TRAJECTORY_AUTH tag), then sends, 0.3 s apart:
//   1. a plan without a tag (plan id + 1000)          → the driver must say "unsigned"
//   2. a plan signed with another key (plan id + 2000) → "forged"
//   3. the genuine tag with tampered plan bytes        → "unsigned" (no tag for these bytes)
//   4. the genuine tag and plan again (a replay)       → "replayed"
//   5. an ESTOP release signed with another key        → "forged"
//   6. a TASK (back to the plan's start) without a tag → the planner must say "unsigned"
//   7. the same TASK signed with another key           → "forged"
// Prints the genuine plan id. Usage: command_forger LCM_URL
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>
#include <vector>

#include <phri/bus/command_auth.hpp>
#include <phri/command_auth_t.hpp>
#include <phri/estop_t.hpp>
#include <phri/task_t.hpp>
#include <phri/trajectory_t.hpp>

namespace {

struct Heard {
  std::optional<phri::command_auth_t> tag;
  std::vector<uint8_t> plan_bytes;
  std::optional<phri::trajectory_t> plan;
  void onTag(const lcm::ReceiveBuffer*, const std::string&, const phri::command_auth_t* t) {
    if (!plan) tag = *t;
  }
  void onPlan(const lcm::ReceiveBuffer* rbuf, const std::string&, const phri::trajectory_t* m) {
    if (plan || !tag) return;
    plan = *m;
    const auto* data = static_cast<const uint8_t*>(rbuf->data);
    plan_bytes.assign(data, data + rbuf->data_size);
  }
};

template <class Message>
std::vector<uint8_t> encode(const Message& m) {
  std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

void pause() { std::this_thread::sleep_for(std::chrono::milliseconds(300)); }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s LCM_URL\n", argv[0]);
    return 2;
  }
  lcm::LCM bus(argv[1]);
  if (!bus.good()) return 2;
  Heard heard;
  bus.subscribe("TRAJECTORY_AUTH", &Heard::onTag, &heard);
  bus.subscribe("TRAJECTORY", &Heard::onPlan, &heard);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!heard.plan && std::chrono::steady_clock::now() < deadline) bus.handleTimeout(100);
  if (!heard.plan) {
    std::fprintf(stderr, "command_forger: no signed TRAJECTORY heard\n");
    return 1;
  }
  const phri::trajectory_t genuine = *heard.plan;
  phri::CommandSigner intruder(std::vector<uint8_t>(32, 0x42), "phri-planner", heard.tag->counter + 1'000'000);

  phri::trajectory_t unsigned_plan = genuine;
  unsigned_plan.plan_id += 1000;
  bus.publish("TRAJECTORY", &unsigned_plan);
  pause();
  phri::trajectory_t forged = genuine;
  forged.plan_id += 2000;
  const std::vector<uint8_t> forged_bytes = encode(forged);
  const phri::command_auth_t forged_tag = intruder.sign("TRAJECTORY", forged_bytes, forged.utime);
  bus.publish("TRAJECTORY_AUTH", &forged_tag);
  bus.publish("TRAJECTORY", forged_bytes.data(), static_cast<unsigned>(forged_bytes.size()));
  pause();
  std::vector<uint8_t> tampered = heard.plan_bytes;
  tampered[tampered.size() - 9] ^= 0x10;  // a bit of the last waypoint
  bus.publish("TRAJECTORY_AUTH", &*heard.tag);
  bus.publish("TRAJECTORY", tampered.data(), static_cast<unsigned>(tampered.size()));
  pause();
  bus.publish("TRAJECTORY_AUTH", &*heard.tag);
  bus.publish("TRAJECTORY", heard.plan_bytes.data(), static_cast<unsigned>(heard.plan_bytes.size()));
  pause();
  phri::estop_t release;
  release.utime = genuine.utime;
  release.source = "intruder";
  release.engage = false;
  release.reason = "forged release";
  const std::vector<uint8_t> release_bytes = encode(release);
  const phri::command_auth_t release_tag = intruder.sign("ESTOP", release_bytes, release.utime);
  bus.publish("ESTOP_AUTH", &release_tag);
  bus.publish("ESTOP", release_bytes.data(), static_cast<unsigned>(release_bytes.size()));
  pause();
  phri::task_t task{};
  task.utime = genuine.utime;
  task.task_id = 1'000'000;
  task.name = "intruder";
  task.goal_type = phri::task_t::GOAL_JOINTS;
  task.num_joints = genuine.num_joints;
  task.goal_joints = genuine.waypoints.front();
  task.duration = 20.0;
  task.waypoint_spacing = 0.5;
  bus.publish("TASK", &task);
  pause();
  task.task_id += 1;
  const std::vector<uint8_t> task_bytes = encode(task);
  const phri::command_auth_t task_tag = intruder.sign("TASK", task_bytes, task.utime);
  bus.publish("TASK_AUTH", &task_tag);
  bus.publish("TASK", task_bytes.data(), static_cast<unsigned>(task_bytes.size()));
  pause();
  std::printf("%lld\n", static_cast<long long>(genuine.plan_id));
  return 0;
}
