#include "fesctl/emulator/rehastim1_device.hpp"

#include <algorithm>
#include <stdexcept>

namespace fesctl::emulator {

namespace sm1 = devices::sm1;

namespace {
int count_bits(unsigned v) {
  int n = 0;
  for (; v != 0; v >>= 1) n += static_cast<int>(v & 1u);
  return n;
}
double t1_ms(const sm1::Init& i) { return i.main_time_code * 0.5 + 1.0; }
double t2_ms(const sm1::Init& i) { return i.group_time_code * 0.5 + 1.5; }
}  // namespace

Rehastim1Device::Rehastim1Device(std::shared_ptr<CrankModel> crank) : crank_(std::move(crank)) {
  if (!crank_) throw std::invalid_argument("Rehastim1Device: crank model is null");
}

std::vector<std::uint8_t> Rehastim1Device::take_output() {
  std::vector<std::uint8_t> out;
  out.swap(out_);
  return out;
}

void Rehastim1Device::reply(sm1::Ident ident, bool ok) {
  out_.push_back(sm1::encode_ack({ident, ok}));
  ++(ok ? stats_.acks : stats_.nacks);
}

void Rehastim1Device::receive(std::span<const std::uint8_t> bytes, double t_s) {
  tick(t_s);
  for (std::uint8_t b : bytes) {
    if (decoder_.push(b)) {
      ++stats_.commands;
      handle(decoder_.command(), t_s);
    } else {
      sm1::Ident failed;
      if (decoder_.checksum_failed(failed)) reply(failed, false);
    }
  }
}

void Rehastim1Device::handle(const sm1::Command& c, double t_s) {
  switch (c.ident) {
    case sm1::Ident::init: {
      const sm1::Init& i = c.init;
      const int n_a = count_bits(i.channel_stim & 0x0Fu);
      const int n_b = count_bits(i.channel_stim & 0xF0u);
      const double t2 = t2_ms(i);
      const bool one_shot = i.main_time_code == 0;
      const double t1 = t1_ms(i);
      const bool ok = i.channel_stim != 0 && t2 >= 3.0 && t2 <= 16.0 &&
                      t2 >= 1.5 * std::max(n_a, n_b) &&                       // (5.30)
                      (one_shot || (t1 >= 3.0 && t1 <= 1023.5 && t1 >= t2 + 1.5));  // (5.31)
      if (!ok) {
        decoder_.set_update_channels(initialised_ ? count_bits(init_.channel_stim) : 0);
        reply(sm1::Ident::init, false);
        return;
      }
      init_ = i;
      initialised_ = true;
      stimulating_ = false;
      update_ = sm1::Update{};
      update_.count = static_cast<std::uint8_t>(count_bits(i.channel_stim));
      reply(sm1::Ident::init, true);
      return;
    }
    case sm1::Ident::update: {
      if (!initialised_) {
        reply(sm1::Ident::update, false);
        return;
      }
      for (std::size_t k = 0; k < c.update.count; ++k) {
        const sm1::ChannelUpdate& ch = c.update.channels[k];
        const bool pw_ok = ch.pulse_width_us == 0 ||
                           (ch.pulse_width_us >= sm1::kMinPulseWidth_us &&
                            ch.pulse_width_us <= sm1::kMaxPulseWidth_us);
        const bool group_ok = init_.main_time_code == 0 ||
                              t1_ms(init_) >= (ch.mode + 1) * t2_ms(init_) + 1.5;  // (5.31)
        if (ch.mode > 2 || !pw_ok || ch.current_mA > sm1::kMaxCurrent_mA || !group_ok) {
          reply(sm1::Ident::update, false);
          return;
        }
      }
      update_ = c.update;
      if (!stimulating_) next_pass_s_ = t_s;
      stimulating_ = true;
      reply(sm1::Ident::update, true);
      if (init_.main_time_code == 0) list_pass(t_s);
      return;
    }
    case sm1::Ident::stop:
      initialised_ = false;
      stimulating_ = false;
      decoder_.set_update_channels(0);
      reply(sm1::Ident::stop, true);
      return;
    case sm1::Ident::single_pulse: {
      const sm1::SinglePulse& p = c.single_pulse;
      const bool ok = p.pulse_width_us <= sm1::kMaxPulseWidth_us &&
                      p.current_mA <= sm1::kMaxCurrent_mA;
      if (ok) {
        crank_->advance_to(t_s);
        crank_->deliver(p.channel_index,
                        devices::ChannelPulse{static_cast<double>(p.current_mA),
                                              static_cast<double>(p.pulse_width_us),
                                              devices::PulseMode::single});
        ++stats_.single_pulses;
        if (p.current_mA > 0 && p.pulse_width_us > 0) stats_.last_pulse_t_s = t_s;
      }
      reply(sm1::Ident::single_pulse, ok);
      return;
    }
  }
}

void Rehastim1Device::list_pass(double t_s) {
  ++stats_.list_passes;
  crank_->advance_to(t_s);
  const bool lf_pass = init_.n_factor == 0 || pass_index_ % (init_.n_factor + 1u) == 0;
  bool any = false;
  std::size_t slot = 0;
  for (int ch = 0; ch < 8; ++ch) {
    if ((init_.channel_stim & (1u << ch)) == 0) continue;
    const sm1::ChannelUpdate& u = update_.channels[slot++];
    if ((init_.channel_lf & (1u << ch)) != 0 && !lf_pass) continue;
    if (u.current_mA == 0 || u.pulse_width_us == 0) continue;
    crank_->deliver(ch, devices::ChannelPulse{static_cast<double>(u.current_mA),
                                              static_cast<double>(u.pulse_width_us),
                                              static_cast<devices::PulseMode>(u.mode)});
    any = true;
  }
  ++pass_index_;
  if (any) stats_.last_pulse_t_s = t_s;
}

void Rehastim1Device::tick(double t_s) {
  if (!stimulating_ || init_.main_time_code == 0) return;
  const double t1 = t1_ms(init_) / 1000.0;
  int guard = 0;
  while (next_pass_s_ <= t_s && guard++ < 1000) {
    list_pass(next_pass_s_);
    next_pass_s_ += t1;
  }
}

}  // namespace fesctl::emulator
