#include <phri/viz/web_server.hpp>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <phri/viz/client_queue.hpp>

namespace phri::viz {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

std::string contentType(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".urdf" || ext == ".xml") return "application/xml";
  if (ext == ".png") return "image/png";
  if (ext == ".stl") return "model/stl";
  if (ext == ".dae") return "model/vnd.collada+xml";
  return "application/octet-stream";
}

/// A URL path that may name a file under the web root: only [A-Za-z0-9._/-], no "..".
bool plainPath(const std::string& path) {
  if (path.empty() || path[0] != '/' || path.find("..") != std::string::npos) return false;
  return std::all_of(path.begin(), path.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '/' || c == '-';
  });
}

}  // namespace

void checkBindAddress(const std::string& text, const std::string& where) {
  boost::system::error_code ec;
  asio::ip::make_address(text, ec);
  if (ec) throw InputError(where, "'" + text + "' is not an IPv4 or IPv6 address");
}

struct WebServer::Impl {
  struct Page : std::enable_shared_from_this<Page> {
    Page(tcp::socket socket, Impl& server, int64_t id, size_t capacity)
        : ws(std::move(socket)), server(server), id(id), queue(capacity) {}
    websocket::stream<tcp::socket> ws;
    Impl& server;
    int64_t id;
    ClientQueue queue;    // guarded by server.mutex, as are the two flags
    bool writing = false;
    bool ready = false;   // has its snapshot: broadcasts reach it
    beast::flat_buffer incoming;

    void readLoop() {  // the page sends nothing we use; reading notices its close
      ws.async_read(incoming, [self = shared_from_this()](beast::error_code ec, size_t) {
        if (ec) return self->server.remove(self->id);
        self->incoming.consume(self->incoming.size());
        self->readLoop();
      });
    }
    void writeNext() {  // on the server's thread only
      Frame frame;
      {
        std::lock_guard<std::mutex> lock(server.mutex);
        frame = queue.pop();
        if (!frame) {
          writing = false;
          return;
        }
      }
      ws.text(true);
      ws.async_write(asio::buffer(*frame), [self = shared_from_this(), frame](beast::error_code ec, size_t) {
        if (ec) return self->server.remove(self->id);
        self->writeNext();
      });
    }
  };

  struct HttpSession : std::enable_shared_from_this<HttpSession> {
    HttpSession(tcp::socket socket, Impl& server) : stream(std::move(socket)), server(server) {}
    beast::tcp_stream stream;
    Impl& server;
    beast::flat_buffer buffer;
    std::optional<http::request_parser<http::string_body>> parser;

    void read() {
      parser.emplace();
      parser->body_limit(16 * 1024);  // the page sends GETs only
      stream.expires_after(std::chrono::seconds(30));
      http::async_read(stream, buffer, *parser, [self = shared_from_this()](beast::error_code ec, size_t) {
        if (ec) return;  // closed, timed out or not HTTP: drop the connection
        self->handle(self->parser->release());
      });
    }
    void handle(http::request<http::string_body> request) {
      if (websocket::is_upgrade(request) && request.target() == "/ws") {
        stream.expires_never();
        return server.upgrade(stream.release_socket(), std::move(request));
      }
      auto response = std::make_shared<http::response<http::string_body>>(server.respond(request));
      response->keep_alive(request.keep_alive());
      http::async_write(stream, *response, [self = shared_from_this(), response](beast::error_code ec, size_t) {
        if (ec || !response->keep_alive()) return (void)self->stream.socket().shutdown(tcp::socket::shutdown_send, ec);
        self->read();
      });
    }
  };

  Impl(const ServerOptions& options, std::string root, std::map<std::string, std::string> extra)
      : web_root(std::move(root)), files(std::move(extra)), capacity(static_cast<size_t>(options.queue_frames)) {
    checkBindAddress(options.bind_address, "viz bind_address");
    const tcp::endpoint endpoint(asio::ip::make_address(options.bind_address), static_cast<unsigned short>(options.port));
    boost::system::error_code ec;
    acceptor.open(endpoint.protocol(), ec);
    if (!ec) acceptor.set_option(asio::socket_base::reuse_address(true), ec);
    if (!ec) acceptor.bind(endpoint, ec);
    if (!ec) acceptor.listen(asio::socket_base::max_listen_connections, ec);
    if (ec) {
      throw std::runtime_error("cannot listen on " + options.bind_address + ":" + std::to_string(options.port) + ": " + ec.message());
    }
    port = acceptor.local_endpoint().port();
    accept();
    thread = std::thread([this] { ioc.run(); });
  }
  ~Impl() {
    ioc.stop();
    if (thread.joinable()) thread.join();
  }

  void accept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (ec == asio::error::operation_aborted) return;
      if (!ec) std::make_shared<HttpSession>(std::move(socket), *this)->read();
      accept();
    });
  }

  http::response<http::string_body> respond(const http::request<http::string_body>& request) const {
    auto reply = [&](http::status status, std::string body, const std::string& type) {
      http::response<http::string_body> r{status, request.version()};
      r.set(http::field::content_type, type);
      r.set(http::field::cache_control, "no-store");
      r.set("X-Content-Type-Options", "nosniff");
      r.body() = request.method() == http::verb::head ? std::string() : std::move(body);
      r.prepare_payload();
      return r;
    };
    if (request.method() != http::verb::get && request.method() != http::verb::head) {
      return reply(http::status::method_not_allowed, "GET only\n", "text/plain");
    }
    std::string target(request.target());
    target = target.substr(0, target.find('?'));
    if (target == "/") target = "/index.html";
    std::string path;
    if (const auto named = files.find(target); named != files.end()) {
      path = named->second;
    } else if (plainPath(target)) {
      path = web_root + target;
    }
    std::error_code fs_error;
    if (path.empty() || !std::filesystem::is_regular_file(path, fs_error)) {
      return reply(http::status::not_found, "not found\n", "text/plain");
    }
    std::ifstream in(path, std::ios::binary);
    std::ostringstream body;
    body << in.rdbuf();
    return reply(http::status::ok, body.str(), contentType(path));
  }

  void upgrade(tcp::socket socket, http::request<http::string_body> request) {
    std::shared_ptr<Page> page;
    {
      std::lock_guard<std::mutex> lock(mutex);
      page = std::make_shared<Page>(std::move(socket), *this, next_id++, capacity);
    }
    page->ws.async_accept(request, [this, page](beast::error_code ec) {
      if (ec) return;
      {
        std::lock_guard<std::mutex> lock(mutex);
        pages[page->id] = page;
        joined.push_back(page->id);
      }
      page->readLoop();
    });
  }

  void remove(int64_t id) {
    std::lock_guard<std::mutex> lock(mutex);
    pages.erase(id);
  }

  // Under `mutex`. A page that loses a frame is behind: it waits for a fresh snapshot.
  void enqueue(const std::shared_ptr<Page>& page, Frame frame) {
    if (page->queue.push(std::move(frame))) {
      ++dropped;
      if (page->ready) {
        page->ready = false;
        joined.push_back(page->id);
      }
    }
    if (!page->writing) {
      page->writing = true;
      asio::post(ioc, [page] { page->writeNext(); });
    }
  }

  asio::io_context ioc{1};  // first member: destroyed last, after every socket
  tcp::acceptor acceptor{ioc};
  std::string web_root;
  std::map<std::string, std::string> files;
  size_t capacity;
  int port = 0;
  mutable std::mutex mutex;
  std::map<int64_t, std::shared_ptr<Page>> pages;
  std::vector<int64_t> joined;
  int64_t next_id = 0, dropped = 0;
  std::thread thread;
};

WebServer::WebServer(const ServerOptions& options, std::string web_root, std::map<std::string, std::string> files)
    : impl_(std::make_unique<Impl>(options, std::move(web_root), std::move(files))) {}

WebServer::~WebServer() = default;

int WebServer::port() const { return impl_->port; }

void WebServer::broadcast(const std::string& frame) {
  const Frame shared = std::make_shared<const std::string>(frame);
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (const auto& [id, page] : impl_->pages) {
    if (page->ready) impl_->enqueue(page, shared);
  }
}

std::vector<int64_t> WebServer::takeJoined() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<int64_t> out;
  for (const int64_t id : impl_->joined) {
    if (std::find(out.begin(), out.end(), id) == out.end()) out.push_back(id);
  }
  impl_->joined.clear();
  return out;
}

void WebServer::send(int64_t client, const std::string& frame) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const auto found = impl_->pages.find(client);
  if (found == impl_->pages.end()) return;
  found->second->queue.clear();
  found->second->ready = true;
  impl_->enqueue(found->second, std::make_shared<const std::string>(frame));
}

WebServer::Stats WebServer::stats() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  Stats s;
  s.pages = static_cast<int>(impl_->pages.size());
  s.dropped = impl_->dropped;
  for (const auto& [id, page] : impl_->pages) s.queued_max = std::max(s.queued_max, page->queue.size());
  return s;
}

}  // namespace phri::viz
