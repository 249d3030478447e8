#include "fesctl/devices/stimulator_range.hpp"

#include "fesctl/devices/rehastim1/sm1_codec.hpp"
#include "fesctl/devices/rehastim2/sm2_messages.hpp"
#include "fesctl/stim/pulse.hpp"

namespace fesctl::devices {

StimulatorRange sm2_stimulator_range() {
  return {"RehaStim2", sm2::kMaxCurrent_mA, sm2::kMaxPulseWidth_us, 1000.0 / sm2::kMinFirmwarePeriod_ms,
          stim::kMaxStimChannels};
}

StimulatorRange sm1_stimulator_range() {
  // the shortest main period of the ScienceMode1 channel list is 3 ms (thesis §5.5.1)
  return {"RehaStim", sm1::kMaxCurrent_mA, sm1::kMaxPulseWidth_us, 1000.0 / 3.0, stim::kMaxStimChannels};
}

}  // namespace fesctl::devices
