#pragma once
// `fesctl session <name> ... --live HOST:PORT`: the live view of a running session, served
// over HTTP (cpp-httplib) on threads of its own:
//
//   GET  /             the page (live.html with uPlot, embedded in the binary: works offline)
//   GET  /api/state    the newest sample as JSON (runtime/live_feed.hpp's to_json)
//   GET  /api/stream   server-sent events: "samples" (a JSON array, the last 60 s first), "end"
//   POST /api/stop     the operator stop: stores true into the same flag as Ctrl-C
//
// No endpoint can start or raise stimulation or change a parameter. Loopback addresses
// only, unless allow_remote: then every request needs ?token=T (or the X-Fesctl-Token
// header) with the random token printed at start.
//
// The loop never waits for the server: samples come through runtime::LiveFeed (triple
// buffer + lock-free ring); a pump thread moves them into the history the clients read.
// A stalled browser holds only its own connection's thread.
#include <atomic>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "fesctl/runtime/live_feed.hpp"

namespace fesctl::app {

struct LiveEndpoint {
  std::string host;
  int port = 0;  ///< 0: any free port (tests)
};

/// Parses HOST:PORT (IPv6 as [::1]:PORT); throws std::invalid_argument naming the text.
LiveEndpoint parse_live_endpoint(const std::string& text);
/// 127.0.0.0/8, ::1 or "localhost".
bool is_loopback_host(const std::string& host);

class LiveServer {
 public:
  /// Binds and starts serving; throws std::invalid_argument for a non-loopback host without
  /// allow_remote, std::runtime_error when the address cannot be bound.
  LiveServer(runtime::LiveFeed& feed, const LiveEndpoint& endpoint, bool allow_remote,
             std::atomic<bool>& operator_stop, std::string session_name);
  ~LiveServer();
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  /// http://HOST:PORT/ (with ?token=... when a token is required).
  std::string url() const;
  /// The session has returned: clients get an "end" event with `outcome`; waits up to
  /// linger_s for the connected pages to have received it, then stops serving.
  void finish(const nlohmann::json& outcome, double linger_s = 1.0);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace fesctl::app
