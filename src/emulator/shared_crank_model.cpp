#include "fesctl/emulator/shared_crank_model.hpp"

#include <mutex>
#include <stdexcept>

namespace fesctl::emulator {

SharedCrankModel::SharedCrankModel(std::unique_ptr<CrankModel> model) : model_(std::move(model)) {
  if (!model_) throw std::invalid_argument("SharedCrankModel: model is null");
}

void SharedCrankModel::advance_to(double t_s) {
  std::lock_guard lock(mutex_);
  model_->advance_to(t_s);
}
void SharedCrankModel::deliver(int channel, const devices::ChannelPulse& pulse) {
  std::lock_guard lock(mutex_);
  model_->deliver(channel, pulse);
}
void SharedCrankModel::set_gear(int gear) {
  std::lock_guard lock(mutex_);
  model_->set_gear(gear);
}
void SharedCrankModel::set_passive(bool passive, double speed_rpm) {
  std::lock_guard lock(mutex_);
  model_->set_passive(passive, speed_rpm);
}
double SharedCrankModel::angle_deg() const {
  std::lock_guard lock(mutex_);
  return model_->angle_deg();
}
double SharedCrankModel::speed_rpm() const {
  std::lock_guard lock(mutex_);
  return model_->speed_rpm();
}
double SharedCrankModel::torque_Nm() const {
  std::lock_guard lock(mutex_);
  return model_->torque_Nm();
}
double SharedCrankModel::total_charge_uC() const {
  std::lock_guard lock(mutex_);
  return model_->total_charge_uC();
}

}  // namespace fesctl::emulator
