// The generated LCM decoders refuse lengths a message cannot hold (cmake/PhriLcmHarden.cmake):
// a count beyond the bytes left, a negative count, a string length of 0 or less decode to -1
// (lcm-cpp drops the message) instead of allocating or throwing out of lcm.handle().
#include <gtest/gtest.h>

#include <phri/estop_t.hpp>
#include <phri/trajectory_t.hpp>

#include <cstdint>
#include <vector>

namespace phri {
namespace {

template <class Message>
std::vector<uint8_t> encoded(const Message& msg) {
  std::vector<uint8_t> bytes(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

void putInt32(std::vector<uint8_t>& bytes, size_t offset, int32_t value) {  // LCM: big-endian
  const auto u = static_cast<uint32_t>(value);
  for (int i = 0; i < 4; ++i) bytes[offset + i] = static_cast<uint8_t>(u >> (24 - 8 * i));
}

template <class Message>
int decode(const std::vector<uint8_t>& bytes) {
  Message msg;
  return msg.decode(bytes.data(), 0, static_cast<int>(bytes.size()));
}

std::vector<uint8_t> plan() {
  trajectory_t msg;
  msg.num_joints = 2;
  msg.num_waypoints = 2;
  msg.joint_names = {"a", "b"};
  msg.times = {0.0, 1.0};
  msg.waypoints = {{0.0, 0.0}, {1.0, 1.0}};
  msg.num_features = 0;
  return encoded(msg);
}

// trajectory_t: type hash (8 bytes), 4 int64 fields, then num_joints, num_waypoints, num_features.
constexpr size_t kNumJoints = 40, kNumWaypoints = 44;

TEST(LcmDecodeLimits, AWellFormedMessageDecodes) {
  EXPECT_EQ(decode<trajectory_t>(plan()), static_cast<int>(plan().size()));
}

TEST(LcmDecodeLimits, ACountBeyondTheBytesLeftIsRefusedBeforeAllocating) {
  for (const int32_t count : {3, 1 << 20, INT32_MAX}) {
    std::vector<uint8_t> bytes = plan();
    putInt32(bytes, kNumWaypoints, count);
    EXPECT_LT(decode<trajectory_t>(bytes), 0) << count;
  }
}

TEST(LcmDecodeLimits, ANegativeCountIsRefusedNotThrown) {
  for (const size_t offset : {kNumJoints, kNumWaypoints}) {
    std::vector<uint8_t> bytes = plan();
    putInt32(bytes, offset, -1);
    int status = 0;
    EXPECT_NO_THROW(status = decode<trajectory_t>(bytes)) << offset;
    EXPECT_LT(status, 0) << offset;
  }
}

TEST(LcmDecodeLimits, AStringLengthOfZeroOrLessIsRefusedNotThrown) {
  estop_t msg;
  msg.source = "phri estop";
  msg.reason = "test";
  for (const int32_t length : {0, -1, INT32_MIN}) {
    std::vector<uint8_t> bytes = encoded(msg);
    putInt32(bytes, 16, length);  // after the hash and utime: the length of `source`
    int status = 0;
    EXPECT_NO_THROW(status = decode<estop_t>(bytes)) << length;
    EXPECT_LT(status, 0) << length;
  }
}

}  // namespace
}  // namespace phri
