#include "fesctl/devices/rehastim1/rehastim1_driver.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/devices/channel_list_timing.hpp"
#include "fesctl/base/realtime_thread.hpp"

namespace fesctl::devices {
namespace {
using Ms = std::chrono::duration<double, std::milli>;
std::chrono::steady_clock::duration to_duration(double ms) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(Ms(ms));
}
}  // namespace

void Rehastim1Options::validate() const {
  if (!(ack_timeout_ms >= 5.0 && ack_timeout_ms <= 2000.0)) {
    throw std::invalid_argument(
        fmt::format("Rehastim1Options: ack_timeout_ms = {} outside 5..2000", ack_timeout_ms));
  }
  if (max_missed_acks < 1 || max_missed_acks > 20) {
    throw std::invalid_argument(
        fmt::format("Rehastim1Options: max_missed_acks = {} outside 1..20", max_missed_acks));
  }
  if (realtime_priority < 0 || realtime_priority > 99) {
    throw std::invalid_argument(fmt::format(
        "Rehastim1Options: realtime_priority = {} outside 0..99", realtime_priority));
  }
  if (!(keepalive_ms >= 20.0 && keepalive_ms <= 5000.0)) {
    throw std::invalid_argument(
        fmt::format("Rehastim1Options: keepalive_ms = {} outside 20..5000", keepalive_ms));
  }
}

Rehastim1Stimulator::Rehastim1Stimulator(const std::string& port, Rehastim1Options options)
    : options_(options) {
  options_.validate();
  port_ = std::make_unique<SerialPort>(port, SerialSettings::sciencemode1());
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) throw std::runtime_error("Rehastim1Stimulator: eventfd failed");
  diag_.low_latency = port_->low_latency_enabled();
  thread_ = std::thread([this] {
    const bool rt = base::make_current_thread_realtime(options_.realtime_priority);
    {
      std::lock_guard lock(mutex_);
      diag_.realtime = rt;
    }
    run();
  });
}

Rehastim1Stimulator::~Rehastim1Stimulator() {
  stop();
  {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, std::chrono::milliseconds(300),
                 [&] { return port_lost_ || (!initialised_ && !stop_request_ && waiting_ == Wait::none); });
  }
  quit_ = true;
  wake();
  thread_.join();
  ::close(wake_fd_);
}

void Rehastim1Stimulator::wake() noexcept {
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t w = ::write(wake_fd_, &one, sizeof one);
}

void Rehastim1Stimulator::latch(StimulatorFault fault, const char* text) noexcept {
  status_.running = false;
  dirty_ = false;
  ++status_.errors;
  if (status_.fault == StimulatorFault::none) {
    status_.fault = fault;
    std::size_t i = 0;  // truncating copy
    for (; text[i] != '\0' && i + 1 < status_.fault_detail.size(); ++i) {
      status_.fault_detail[i] = text[i];
    }
    status_.fault_detail[i] = '\0';
  }
  if (!port_lost_ && initialised_) stop_request_ = true;
  if (init_pending_) {
    init_pending_ = false;
    init_failed_ = true;
  }
  wake();
  cv_.notify_all();
}

bool Rehastim1Stimulator::send(std::span<const std::uint8_t> bytes, Wait wait,
                               Clock::time_point now) noexcept {
  if (!port_->write_all(bytes)) return false;
  if (any_tx_) diag_.tx_gaps.add(Ms(now - last_tx_).count());
  any_tx_ = true;
  last_tx_ = now;
  ++diag_.commands_sent;
  waiting_ = wait;
  deadline_ = now + to_duration(options_.ack_timeout_ms);
  return true;
}

void Rehastim1Stimulator::on_byte(std::uint8_t b) noexcept {
  sm1::Ack ack;
  if (!sm1::decode_ack(b, ack) || waiting_ == Wait::none) {
    ++diag_.stray_bytes;
    return;
  }
  const sm1::Ident want = waiting_ == Wait::init     ? sm1::Ident::init
                          : waiting_ == Wait::update ? sm1::Ident::update
                                                     : sm1::Ident::stop;
  if (ack.ident != want) {
    ++diag_.stray_bytes;
    return;
  }
  const Wait was = waiting_;
  waiting_ = Wait::none;
  missed_ = 0;
  if (!ack.ok) {
    ++diag_.nacks;
    if (was == Wait::init) {
      init_pending_ = false;
      init_failed_ = true;
      cv_.notify_all();
      return;
    }
    char text[96];
    std::snprintf(text, sizeof text, "RehaStim rejected the %s (NACK)", sm1::to_string(want).data());
    latch(StimulatorFault::device_error, text);
    return;
  }
  ++diag_.acks;
  if (was == Wait::init) {
    init_pending_ = false;
    init_done_ = true;
    initialised_ = true;
    status_.running = true;
    cv_.notify_all();
  } else if (was == Wait::stop) {
    initialised_ = false;
    cv_.notify_all();
  }
}

void Rehastim1Stimulator::service(Clock::time_point now) noexcept {
  if (port_lost_) return;
  if (waiting_ != Wait::none) {
    if (now < deadline_) return;
    ++diag_.missed_acks;
    const Wait was = waiting_;
    waiting_ = Wait::none;
    if (++missed_ >= options_.max_missed_acks || was == Wait::init) {
      if (was == Wait::init) {
        init_pending_ = false;
        init_failed_ = true;
        cv_.notify_all();
        return;
      }
      char text[96];
      std::snprintf(text, sizeof text, "RehaStim: %d commands in a row without acknowledge",
                    missed_);
      const bool stopping = was == Wait::stop;
      latch(StimulatorFault::link_lost, text);
      if (stopping) {
        initialised_ = false;  // give up: the link is gone
        stop_request_ = false;
      }
      return;
    }
    if (was == Wait::stop) stop_request_ = true;  // resend Stop
    if (was == Wait::update) dirty_ = status_.running;
  }
  std::array<std::uint8_t, sm1::kMaxCommandBytes> buf{};
  if (stop_request_) {
    stop_request_ = false;
    send(std::span<const std::uint8_t>(buf.data(), sm1::encode_stop(buf)), Wait::stop, now);
    return;
  }
  if (init_pending_ && !init_done_ && !init_failed_) {
    send(std::span<const std::uint8_t>(buf.data(), sm1::encode(init_, buf)), Wait::init, now);
    return;
  }
  if (!status_.running) return;
  const bool due = now >= last_update_tx_ + to_duration(main_period_ms_);
  const bool keepalive = now >= last_tx_ + to_duration(options_.keepalive_ms);
  if ((dirty_ && due) || keepalive) {
    const std::size_t n = sm1::encode(update_, buf);
    if (send(std::span<const std::uint8_t>(buf.data(), n), Wait::update, now)) {
      last_update_tx_ = now;
      ++status_.updates_sent;
    }
    dirty_ = false;
  }
}

void Rehastim1Stimulator::run() noexcept {
  std::array<std::uint8_t, 256> buf{};
  while (!quit_) {
    Clock::time_point deadline = Clock::now() + std::chrono::milliseconds(20);
    {
      std::lock_guard lock(mutex_);
      if (port_lost_) {
        deadline = Clock::now() + std::chrono::milliseconds(100);
      } else {
        if (waiting_ != Wait::none) deadline = std::min(deadline, deadline_);
        if (dirty_) deadline = std::min(deadline, last_update_tx_ + to_duration(main_period_ms_));
      }
    }
    const auto wait = std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now());
    bool lost = false;
    {
      std::lock_guard lock(mutex_);
      lost = port_lost_;
    }
    long n = 0;
    if (lost) {
      pollfd p{wake_fd_, POLLIN, 0};
      ::poll(&p, 1, 100);
    } else {
      n = port_->read_some(buf, std::max(wait, std::chrono::microseconds(0)), wake_fd_);
    }
    std::uint64_t v = 0;
    [[maybe_unused]] const ssize_t r = ::read(wake_fd_, &v, sizeof v);
    std::lock_guard lock(mutex_);
    if (n < 0) {
      port_lost_ = true;
      latch(StimulatorFault::link_lost, port_->error());
      initialised_ = false;
      apply_loop_inputs();
      loop_.publish(status_);
      continue;
    }
    for (long i = 0; i < n; ++i) on_byte(buf[static_cast<std::size_t>(i)]);
    apply_loop_inputs();
    service(Clock::now());
    loop_.publish(status_);
  }
}

void Rehastim1Stimulator::apply_loop_inputs() noexcept {
  if (const char* detail = loop_.take_fault()) latch(StimulatorFault::limit_violation, detail);
  if (loop_.take_stop()) {
    status_.running = false;
    dirty_ = false;
    if (initialised_ && !port_lost_) stop_request_ = true;
  }
  sm1::Update next;
  while (loop_.pop(next)) {  // the newest wins
    if (status_.running) {
      update_ = next;
      dirty_ = true;
    }
  }
}

void Rehastim1Stimulator::start(const ChannelListConfig& config) {
  const ChannelListCodes codes = check_sm1_channel_list(config);
  std::unique_lock lock(mutex_);
  if (port_lost_) {
    throw std::runtime_error(fmt::format("RehaStim on {}: {}", port_->path(), port_->error()));
  }
  apply_loop_inputs();  // a stop() or old pulses handed over before this start()
  loop_.rearm();
  status_.fault = StimulatorFault::none;
  status_.fault_detail[0] = '\0';
  init_ = sm1::Init{static_cast<std::uint8_t>(config.low_frequency_factor), codes.active_mask,
                    codes.low_frequency_mask, codes.group_time_code, codes.main_time_code};
  active_mask_ = codes.active_mask;
  max_mode_ = config.max_pulse_mode;
  loop_.set_channels(codes.active_mask, static_cast<int>(config.max_pulse_mode));
  main_period_ms_ = config.main_period_ms;
  update_ = sm1::Update{};
  update_.count = static_cast<std::uint8_t>(codes.active_count);
  init_pending_ = true;
  init_done_ = false;
  init_failed_ = false;
  wake();
  cv_.wait_for(lock, std::chrono::duration_cast<std::chrono::milliseconds>(
                         Ms(2.0 * options_.ack_timeout_ms + 500.0)),
               [&] { return init_done_ || init_failed_; });
  loop_.publish(status_);
  if (!init_done_) {
    init_pending_ = false;
    throw std::runtime_error(fmt::format(
        "RehaStim on {}: channel-list init {}", port_->path(),
        init_failed_ && !port_lost_ ? "refused or not acknowledged" : "failed: link lost"));
  }
}

void Rehastim1Stimulator::update(std::span<const ChannelPulse> pulses) noexcept {
  // Lock-free (stimulator_handoff.hpp): validate and encode here, hand the list to the port thread.
  constexpr PulseLimits limits{sm1::kMaxCurrent_mA, sm1::kMaxPulseWidth_us};
  const bool wake_port = loop_.update(pulses, limits, [](auto& channel, const ChannelPulse& p) {
    long pw = std::lround(p.pulse_width_us);
    if (pw < sm1::kMinPulseWidth_us) pw = 0;  // the device accepts 0 or 10..500 us
    channel.current_mA = static_cast<std::uint8_t>(2 * std::lround(p.current_mA / 2.0));
    channel.pulse_width_us = static_cast<std::uint16_t>(pw);
    channel.mode = static_cast<std::uint8_t>(p.mode);
  });
  if (wake_port) wake();
}

void Rehastim1Stimulator::stop() noexcept {
  loop_.stop();
  wake();
}

StimulatorStatus Rehastim1Stimulator::status() const noexcept { return loop_.status(); }

double Rehastim1Stimulator::delivery_latency_s(const ChannelListConfig& config) const noexcept {
  sm1::Update update;
  for (bool a : config.active) update.count = static_cast<std::uint8_t>(update.count + (a ? 1 : 0));
  std::array<std::uint8_t, 64> bytes{};
  const double frame_s = static_cast<double>(sm1::encode(update, bytes)) * 12.0 / 115200.0;
  return config.one_shot ? frame_s : frame_s + 0.5e-3 * config.main_period_ms;
}

Rehastim1Diagnostics Rehastim1Stimulator::diagnostics() const {
  std::lock_guard lock(mutex_);
  Rehastim1Diagnostics d = diag_;
  d.updates_dropped = loop_.dropped();
  return d;
}

}  // namespace fesctl::devices
