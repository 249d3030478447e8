#include "live_server.hpp"

#include <arpa/inet.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>
#include <utility>

#include <fmt/format.h>
#include <httplib.h>

namespace fesctl::app {

// live/live.html with uPlot inlined, generated at build time (live/embed_page.cmake).
extern const unsigned char kLivePageHtml[];
extern const std::size_t kLivePageHtmlSize;

namespace {

constexpr std::size_t kHistorySamples = 1200;  // 60 s at the 20 Hz tick of the cycling loop
constexpr auto kPumpPeriod = std::chrono::milliseconds(25);
constexpr auto kStreamWait = std::chrono::milliseconds(500);

std::string random_token() {
  std::random_device rd;
  std::string t;
  for (int i = 0; i < 4; ++i) t += fmt::format("{:08x}", rd());
  return t;
}

bool same_token(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned diff = 0;  // no early exit: the time does not tell how much of a guess was right
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace

LiveEndpoint parse_live_endpoint(const std::string& text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw std::invalid_argument(fmt::format("--live {}: expected HOST:PORT, e.g. 127.0.0.1:8765", text));
  }
  LiveEndpoint e;
  e.host = text.substr(0, colon);
  if (e.host.size() > 2 && e.host.front() == '[' && e.host.back() == ']')
    e.host = e.host.substr(1, e.host.size() - 2);
  const std::string port = text.substr(colon + 1);
  if (port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
      std::stoi(port) > 65535) {
    throw std::invalid_argument(fmt::format("--live {}: port '{}' is not in 0..65535", text, port));
  }
  e.port = std::stoi(port);
  return e;
}

bool is_loopback_host(const std::string& host) {
  if (host == "localhost") return true;
  in_addr v4{};
  if (inet_pton(AF_INET, host.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, host.c_str(), &v6) == 1) return IN6_IS_ADDR_LOOPBACK(&v6);
  return false;
}

struct LiveServer::Impl {
  runtime::LiveFeed& feed;
  std::atomic<bool>& operator_stop;
  std::string session_name;
  std::string host;
  int port = 0;
  std::string token;  ///< empty: none required (loopback)
  httplib::Server server;
  std::thread listener, pump;

  std::mutex latest_mutex;  ///< lets the pump and the stop take turns reading feed.latest()
  std::mutex m;             ///< guards everything below; never taken by the loop
  std::condition_variable cv;
  std::deque<std::pair<std::uint64_t, std::string>> history;  ///< (seq, sample JSON)
  runtime::LiveSample latest{};
  bool ended = false, quit = false, stop_requested = false;
  std::string end_json;
  int streams = 0, ends_delivered = 0;

  Impl(runtime::LiveFeed& f, std::atomic<bool>& stop, std::string name)
      : feed(f), operator_stop(stop), session_name(std::move(name)) {}

  nlohmann::json sample_json(const runtime::LiveSample& s) const {
    return runtime::to_json(s, feed.trial_name(s.trial), feed.stage());
  }

  void pump_loop() {
    runtime::LiveSample s;
    std::unique_lock lock(m);
    while (!quit) {
      lock.unlock();
      std::vector<std::pair<std::uint64_t, std::string>> fresh;
      while (feed.try_pop(s)) fresh.emplace_back(s.seq, sample_json(s).dump());
      runtime::LiveSample newest;
      {
        const std::lock_guard latest_lock(latest_mutex);
        newest = feed.latest();
      }
      lock.lock();
      for (auto& f : fresh) history.push_back(std::move(f));
      while (history.size() > kHistorySamples) history.pop_front();
      latest = newest;
      if (!fresh.empty()) cv.notify_all();
      cv.wait_for(lock, kPumpPeriod, [this] { return quit; });
    }
  }

  nlohmann::json state() {
    runtime::LiveSample s;
    bool has_ended = false, stopping = false;
    std::string outcome;
    {
      const std::lock_guard lock(m);
      s = latest;
      has_ended = ended;
      stopping = stop_requested;
      outcome = end_json;
    }
    nlohmann::json j = sample_json(s);
    if (s.seq == 0) {  // nothing published yet: no sample to show
      for (const char* k :
           {"t_s", "cadence_rpm", "reference_rpm", "angle_rad", "torque_Nm", "resistance", "power_W"}) {
        j[k] = nullptr;
      }
    }
    j["session"] = session_name;
    j["operator_stop_requested"] = stopping;
    j["stream_samples_dropped"] = feed.dropped();
    j["ended"] = has_ended;
    j["outcome"] = has_ended ? nlohmann::json::parse(outcome) : nlohmann::json(nullptr);
    return j;
  }

  void stream(httplib::Response& res) {
    auto last = std::make_shared<std::uint64_t>(0);
    {
      const std::lock_guard lock(m);
      ++streams;
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, last](std::size_t, httplib::DataSink& sink) {
          std::string out;
          bool end = false;
          {
            std::unique_lock lock(m);
            cv.wait_for(lock, kStreamWait,
                        [&] { return quit || ended || (!history.empty() && history.back().first > *last); });
            std::string batch;
            for (const auto& [seq, text] : history) {
              if (seq <= *last) continue;
              batch += (batch.empty() ? "" : ",") + text;
              *last = seq;
            }
            if (!batch.empty()) out = "event: samples\ndata: [" + batch + "]\n\n";
            if (ended) out += "event: end\ndata: " + end_json + "\n\n";
            end = ended || quit;
          }
          if (out.empty()) out = ": waiting\n\n";  // keeps the connection (and its loss) visible
          if (!sink.write(out.data(), out.size())) return false;
          if (end) {
            {
              const std::lock_guard lock(m);
              ++ends_delivered;
            }
            cv.notify_all();
            sink.done();
          }
          return true;
        },
        [this](bool) {
          {
            const std::lock_guard lock(m);
            --streams;
          }
          cv.notify_all();
        });
  }

  void routes() {
    server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      if (token.empty()) return httplib::Server::HandlerResponse::Unhandled;
      const std::string given =
          req.has_param("token") ? req.get_param_value("token") : req.get_header_value("X-Fesctl-Token");
      if (same_token(given, token)) return httplib::Server::HandlerResponse::Unhandled;
      res.status = 403;
      res.set_content(R"json({"error": "missing or wrong token (printed by fesctl at start)"})json",
                      "application/json");
      return httplib::Server::HandlerResponse::Handled;
    });
    server.Get("/", [](const httplib::Request&, httplib::Response& res) {
      res.set_content(reinterpret_cast<const char*>(kLivePageHtml), kLivePageHtmlSize,
                      "text/html; charset=utf-8");
    });
    server.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-cache");
      res.set_content(state().dump(), "application/json");
    });
    server.Get("/api/stream", [this](const httplib::Request&, httplib::Response& res) { stream(res); });
    server.Post("/api/stop", [this](const httplib::Request&, httplib::Response& res) {
      bool first = false;
      {
        const std::lock_guard lock(m);
        first = !stop_requested;
        stop_requested = true;
      }
      operator_stop.store(true);  // exactly what the Ctrl-C handler does
      // the newest tick published when the flag was set: the loop stops at the next one
      runtime::LiveSample newest;
      {
        const std::lock_guard latest_lock(latest_mutex);
        newest = feed.latest();
      }
      if (first) std::fprintf(stderr, "fesctl: operator stop from the live view\n");
      const nlohmann::json answer{
          {"operator_stop_requested", true},
          {"t_s_at_request", newest.seq == 0 ? nlohmann::json(nullptr) : nlohmann::json(newest.t_s)}};
      res.set_content(answer.dump(), "application/json");
    });
  }
};

LiveServer::LiveServer(runtime::LiveFeed& feed, const LiveEndpoint& endpoint, bool allow_remote,
                       std::atomic<bool>& operator_stop, std::string session_name)
    : impl_(std::make_unique<Impl>(feed, operator_stop, std::move(session_name))) {
  if (!allow_remote && !is_loopback_host(endpoint.host)) {
    throw std::invalid_argument(fmt::format(
        "--live {}:{}: '{}' is not a loopback address (127.0.0.1, ::1, localhost); add "
        "--live-allow-remote to serve other machines (every request then needs the printed token)",
        endpoint.host, endpoint.port, endpoint.host));
  }
  Impl& s = *impl_;
  s.host = endpoint.host;
  if (allow_remote) s.token = random_token();
  s.routes();
  s.server.set_write_timeout(1, 0);  // a stalled browser gives up its connection, not more
  s.server.set_keep_alive_timeout(2);
  if (endpoint.port == 0) {
    s.port = s.server.bind_to_any_port(endpoint.host);
  } else {
    s.port = s.server.bind_to_port(endpoint.host, endpoint.port) ? endpoint.port : -1;
  }
  if (s.port <= 0) {
    throw std::runtime_error(
        fmt::format("--live {}:{}: cannot listen there (in use, or not an address of this machine)",
                    endpoint.host, endpoint.port));
  }
  s.pump = std::thread([&s] { s.pump_loop(); });
  s.listener = std::thread([&s] { s.server.listen_after_bind(); });
}

LiveServer::~LiveServer() {
  Impl& s = *impl_;
  {
    const std::lock_guard lock(s.m);
    s.quit = true;
  }
  s.cv.notify_all();
  s.server.stop();
  if (s.listener.joinable()) s.listener.join();
  if (s.pump.joinable()) s.pump.join();
}

std::string LiveServer::url() const {
  const bool v6 = impl_->host.find(':') != std::string::npos;
  std::string u = fmt::format("http://{}{}{}:{}/", v6 ? "[" : "", impl_->host, v6 ? "]" : "", impl_->port);
  if (!impl_->token.empty()) u += "?token=" + impl_->token;
  return u;
}

void LiveServer::finish(const nlohmann::json& outcome, double linger_s) {
  Impl& s = *impl_;
  std::this_thread::sleep_for(2 * kPumpPeriod);  // the pump takes the trial's last samples first
  std::unique_lock lock(s.m);
  s.ended = true;
  s.end_json = outcome.dump();
  s.cv.notify_all();
  s.cv.wait_for(lock, std::chrono::duration<double>(linger_s),
                [&s] { return s.ends_delivered >= s.streams; });
}

}  // namespace fesctl::app
