#pragma once
/// @file
/// phri-viz's config file (deploy/config/viz.yaml): the task whose robot and scene it draws,
/// where it listens, how often it sends ARM_STATUS to the page, and what it keeps.

#include <string>
#include <vector>

#include <phri/messages/channels.hpp>
#include <phri/task/task_file.hpp>
#include <phri/util/schema.hpp>
#include <phri/viz/view_state.hpp>
#include <phri/viz/web_server.hpp>

namespace phri {

struct VizServiceConfig {
  std::string source;
  Task task;
  Channels channels;
  viz::ServerOptions server;
  viz::ViewOptions view;
  double arm_status_hz = 30.0;  ///< the issue's bound: ≤ 30 Hz to the page
  std::string web_root;         ///< the built page; empty: the build tree's, else the installed one
  std::string robot_urdf;       ///< the task's URDF file (the page loads it), from the task file
  /// "idle": the whole service under SCHED_IDLE, so it takes only CPU the control loop leaves;
  /// "normal": the scheduler's default.
  std::string cpu_priority = "idle";

  template <class V>
  void visit(V& v) {
    v.file("task", task, loadTask, schema::required());
    v("channel_prefix", channels.prefix);
    server.visit(v);
    v("arm_status_hz", arm_status_hz, schema::positive() & schema::atMost(30));
    v.path("web_root", web_root);
    v("cpu_priority", cpu_priority, schema::oneOf({"idle", "normal"}));
    v.section("view", view);
  }
};

/// Merges `overrides` ("key=value") into the file, reads it, checks the bind address.
VizServiceConfig loadVizConfig(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace phri
