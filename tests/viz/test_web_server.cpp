#include <gtest/gtest.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <phri/viz/web_server.hpp>

namespace phri::viz {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;

class VizWebServer : public ::testing::Test {
 protected:
  void SetUp() override {
    root = std::filesystem::temp_directory_path() / ("phri_viz_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(root);
    std::ofstream(root / "index.html") << "<html>phri</html>";
    std::ofstream(root / "app.js") << "export {};";
    std::ofstream(root.parent_path() / "phri_viz_secret.txt") << "secret";
    std::ofstream(root / "robot_file.urdf") << "<robot/>";
    ServerOptions options;
    options.port = 0;
    options.queue_frames = 8;
    server = std::make_unique<WebServer>(options, root.string(), std::map<std::string, std::string>{
                                                                     {"/robot.urdf", (root / "robot_file.urdf").string()}});
  }
  void TearDown() override {
    server.reset();
    std::filesystem::remove_all(root);
  }

  http::response<http::string_body> get(const std::string& target) {
    tcp::socket socket(ioc);
    socket.connect({asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(server->port())});
    http::request<http::empty_body> request{http::verb::get, target, 11};
    request.set(http::field::host, "127.0.0.1");
    http::write(socket, request);
    beast::flat_buffer buffer;
    http::response<http::string_body> response;
    http::read(socket, buffer, response);
    return response;
  }

  std::unique_ptr<websocket::stream<tcp::socket>> page() {
    auto ws = std::make_unique<websocket::stream<tcp::socket>>(ioc);
    ws->next_layer().connect({asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(server->port())});
    ws->handshake("127.0.0.1", "/ws");
    return ws;
  }

  // The pages that have connected (the server registers a page on its own thread).
  std::vector<int64_t> joined(size_t count) {
    std::vector<int64_t> all;
    for (const auto deadline = Clock::now() + std::chrono::seconds(5); all.size() < count && Clock::now() < deadline;) {
      for (const int64_t id : server->takeJoined()) all.push_back(id);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return all;
  }

  static std::string read(websocket::stream<tcp::socket>& ws) {
    beast::flat_buffer buffer;
    ws.read(buffer);
    return beast::buffers_to_string(buffer.data());
  }

  std::filesystem::path root;
  asio::io_context ioc;
  std::unique_ptr<WebServer> server;
};

TEST_F(VizWebServer, ServesThePageAndTheNamedFilesOnly) {
  auto index = get("/");
  EXPECT_EQ(index.result(), http::status::ok);
  EXPECT_EQ(index.body(), "<html>phri</html>");
  EXPECT_EQ(index[http::field::content_type], "text/html; charset=utf-8");
  EXPECT_EQ(get("/app.js?v=1")[http::field::content_type], "text/javascript; charset=utf-8");
  EXPECT_EQ(get("/robot.urdf").body(), "<robot/>");
  EXPECT_EQ(get("/../phri_viz_secret.txt").result(), http::status::not_found);
  EXPECT_EQ(get("/%2e%2e/phri_viz_secret.txt").result(), http::status::not_found);
  EXPECT_EQ(get("/missing.js").result(), http::status::not_found);
  EXPECT_EQ(get("/robot_file.urdf").result(), http::status::ok);  // under the root
}

TEST_F(VizWebServer, APageGetsItsSnapshotThenTheBroadcastsInOrder) {
  auto ws = page();
  const auto ids = joined(1);
  ASSERT_EQ(ids.size(), 1u);
  server->broadcast("before");  // not ready yet: a page starts from its snapshot
  server->send(ids[0], "snapshot");
  for (int i = 0; i < 5; ++i) server->broadcast("frame " + std::to_string(i));
  EXPECT_EQ(read(*ws), "snapshot");
  for (int i = 0; i < 5; ++i) EXPECT_EQ(read(*ws), "frame " + std::to_string(i));
  EXPECT_EQ(server->stats().pages, 1);
}

TEST_F(VizWebServer, ASlowPageNeverHoldsUpTheCallerAndIsResyncedAfterDrops) {
  auto slow = page();  // connects, never reads
  auto ids = joined(1);
  ASSERT_EQ(ids.size(), 1u);
  server->send(ids[0], "snapshot");
  const std::string big(256 * 1024, 'x');  // fills the socket buffers quickly
  const auto start = Clock::now();
  double worst_ms = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const auto t = Clock::now();
    server->broadcast(big);
    worst_ms = std::max(worst_ms, std::chrono::duration<double, std::milli>(Clock::now() - t).count());
  }
  const double total_s = std::chrono::duration<double>(Clock::now() - start).count();
  const auto stats = server->stats();
  EXPECT_LT(total_s, 5.0);  // 500 MB offered to a page that reads nothing
  EXPECT_LT(worst_ms, 100.0);
  EXPECT_GT(stats.dropped, 0);
  EXPECT_LE(stats.queued_max, 8u);
  // The page lost frames: it is listed again for a fresh snapshot, and gets no broadcasts until then.
  const auto again = server->takeJoined();
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0], ids[0]);
}

TEST_F(VizWebServer, AClosedPageIsForgotten) {
  {
    auto ws = page();
    const auto ids = joined(1);
    ASSERT_EQ(ids.size(), 1u);
    server->send(ids[0], "snapshot");
    ws->next_layer().close();
  }
  for (const auto deadline = Clock::now() + std::chrono::seconds(5); server->stats().pages > 0 && Clock::now() < deadline;) {
    server->broadcast("frame");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(server->stats().pages, 0);
}

TEST(VizWebServerOptions, BindsLoopbackByDefaultAndRefusesBadAddresses) {
  EXPECT_EQ(ServerOptions{}.bind_address, "127.0.0.1");
  EXPECT_THROW(checkBindAddress("localhost", "bind_address"), InputError);
  EXPECT_THROW(checkBindAddress("300.1.1.1", "bind_address"), InputError);
  EXPECT_NO_THROW(checkBindAddress("::1", "bind_address"));
  ServerOptions options;
  options.port = 0;
  WebServer first(options, "/nonexistent", {});
  options.port = first.port();
  EXPECT_THROW(WebServer(options, "/nonexistent", {}), std::runtime_error);  // the port is taken
}

}  // namespace
}  // namespace phri::viz
