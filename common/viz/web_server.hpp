#pragma once
/// @file
/// phri-viz's HTTP and WebSocket server (Boost.Beast), on a thread of its own: the page's files
/// over HTTP, and JSON frames to every page connected at /ws. The caller's thread (the LCM loop)
/// only ever queues frames: each page has a bounded queue that drops its oldest frame when the
/// page is slow (ClientQueue), and a page that has lost frames or just connected is listed by
/// takeJoined() until the caller send()s it a snapshot, so it never shows a state with holes.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <phri/util/schema.hpp>

namespace phri::viz {

struct ServerOptions {
  /// Loopback by default: the page shows the robot's state to anyone who can reach the port.
  std::string bind_address = "127.0.0.1";
  int port = 8080;        ///< 0: any free port (tests)
  int queue_frames = 256; ///< per page

  template <class V>
  void visit(V& v) {
    v("bind_address", bind_address, schema::nonEmpty());
    v("port", port, schema::atLeast(0) & schema::atMost(65535));
    v("queue_frames", queue_frames, schema::atLeast(1));
  }
};

/// Throws InputError(where, ...) unless `text` is a numeric IPv4 or IPv6 address.
void checkBindAddress(const std::string& text, const std::string& where);

class WebServer {
 public:
  /// Serves the files under `web_root` (index.html at /) and `files` (URL path → file, e.g.
  /// "/robot.urdf" → the task's URDF); nothing else. Throws std::runtime_error naming the
  /// address when it cannot listen there.
  WebServer(const ServerOptions& options, std::string web_root, std::map<std::string, std::string> files);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  /// The port listened on (the one chosen when options.port is 0).
  int port() const;
  /// Queues `frame` for every page that has its snapshot. Never waits for a page.
  void broadcast(const std::string& frame);
  /// Pages that need a snapshot (new, or behind after dropped frames), each listed once.
  std::vector<int64_t> takeJoined();
  /// Replaces what page `client` has queued with `frame` (its snapshot); broadcasts reach it
  /// from then on. A page gone in the meantime is ignored.
  void send(int64_t client, const std::string& frame);

  struct Stats {
    int pages = 0;         ///< connected WebSocket pages
    int64_t dropped = 0;   ///< frames dropped from slow pages' queues, in all
    size_t queued_max = 0; ///< the longest page queue now
  };
  Stats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace phri::viz
