// The input devices beside the stimulator: the Razor IMU's "#YPR=" lines, the Arduino
// dial's analogRead() lines, their drivers on a pseudo-terminal standing for the USB
// serial adapter, and their kinds in the registry.
#include <fcntl.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

#include "allocation_counter.hpp"
#include "fesctl/devices/arduino_dial/analog_line_codec.hpp"
#include "fesctl/devices/arduino_dial/arduino_dial_driver.hpp"
#include "fesctl/devices/device_registry.hpp"
#include "fesctl/devices/input_devices.hpp"
#include "fesctl/devices/razor_imu/razor_imu_driver.hpp"
#include "fesctl/devices/razor_imu/razor_ypr_codec.hpp"

namespace fesctl::devices {
namespace {

TEST(RazorYprCodec, DecodesTheFirmwareTextLine) {
  // By hand: the firmware prints yaw, pitch, roll in degrees after "#YPR=".
  const auto a = decode_razor_ypr("#YPR=-155.73,-10.12,2.34");
  ASSERT_TRUE(a.has_value());
  EXPECT_DOUBLE_EQ(a->yaw_deg, -155.73);
  EXPECT_DOUBLE_EQ(a->pitch_deg, -10.12);
  EXPECT_DOUBLE_EQ(a->roll_deg, 2.34);
  for (const char* bad : {"", "#YPR=", "#YPR=1,2", "#YPR=1,2,3,4", "#YPR=1,x,3", "#YPR=1,2,3 ", "YPR=1,2,3",
                          "#SYNCH00", "#YPR=nan,0,0", "#YPR=1,,3"}) {
    EXPECT_FALSE(decode_razor_ypr(bad).has_value()) << bad;
  }
}

TEST(AnalogLineCodec, DecodesAnalogReadSerialLines) {
  // By hand: AnalogReadSerial prints analogRead(A0), 0 .. 1023.
  EXPECT_EQ(decode_analog_line("0", 1023), 0);
  EXPECT_EQ(decode_analog_line(" 512 ", 1023), 512);
  EXPECT_EQ(decode_analog_line("1023", 1023), 1023);
  for (const char* bad : {"", "1024", "-1", "12.5", "abc", "5 6"}) {
    EXPECT_FALSE(decode_analog_line(bad, 1023).has_value()) << bad;
  }
}

TEST(InputCodecs, AllocateNothing) {
  fesctl::testing::AllocationCounter counter;
  double sum = 0.0;
  for (int i = 0; i < 100; ++i) {
    sum += decode_razor_ypr("#YPR=-155.73,-10.12,2.34")->pitch_deg;
    sum += *decode_analog_line("1000", 1023);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_NEAR(sum, 100 * (1000 - 10.12), 1e-9);
}

// A pseudo-terminal: the driver opens the slave like a USB serial adapter, the test writes
// the device's lines into the master.
class Pty {
 public:
  Pty() {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) throw std::runtime_error("pty");
    char name[128] = {};
    if (::ptsname_r(master_, name, sizeof name) != 0) throw std::runtime_error("ptsname");
    path_ = name;
    keep_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
    termios tio{};
    if (::tcgetattr(keep_, &tio) == 0) {
      ::cfmakeraw(&tio);
      ::tcsetattr(keep_, TCSANOW, &tio);
    }
  }
  ~Pty() {
    ::close(keep_);
    ::close(master_);
  }
  const std::string& path() const { return path_; }
  void write(const std::string& s) {
    ASSERT_EQ(::write(master_, s.data(), s.size()), static_cast<long>(s.size()));
  }
  std::string read_available() {
    std::string out;
    char buf[64];
    ::fcntl(master_, F_SETFL, O_NONBLOCK);
    long n = 0;
    while ((n = ::read(master_, buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
    return out;
  }

 private:
  int master_ = -1;
  int keep_ = -1;
  std::string path_;
};

template <class Pred>
bool wait_for(Pred pred) {
  for (int i = 0; i < 200; ++i) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred();
}

TEST(RazorImuDriver, StreamsThePitchAndGoesStale) {
  Pty pty;
  RazorImuOptions o;
  o.stale_ms = 300.0;
  RazorImuPitchSensor imu(pty.path(), o);
  EXPECT_FALSE(imu.read().valid);  // nothing received yet
  EXPECT_TRUE(wait_for([&] { return pty.read_available().find("#ot#o1") != std::string::npos; }));
  pty.write("#SYNCH00\r\n#YPR=10.0,-12.5,3.0\r\n");
  ASSERT_TRUE(wait_for([&] { return imu.read().valid; }));
  PitchSample s = imu.read();
  EXPECT_DOUBLE_EQ(s.pitch_deg, -12.5);
  EXPECT_EQ(s.sequence, 1u);
  EXPECT_EQ(imu.bad_lines(), 1u);  // the #SYNCH answer
  pty.write("#YPR=10.0,-11");      // a line in two pieces
  pty.write(".5,3.0\r\n");
  ASSERT_TRUE(wait_for([&] { return imu.read().sequence == 2u; }));
  EXPECT_DOUBLE_EQ(imu.read().pitch_deg, -11.5);
  EXPECT_FALSE(imu.faulted());
  // no new line for longer than stale_ms: invalid, so the runtime's stale check stops
  EXPECT_TRUE(wait_for([&] { return !imu.read().valid; }));
}

TEST(RazorImuDriver, RollAxisAndAnUnopenablePortNamesIt) {
  Pty pty;
  RazorImuOptions o;
  o.use_roll = true;
  RazorImuPitchSensor imu(pty.path(), o);
  pty.write("#YPR=1,2,-33.25\n");
  ASSERT_TRUE(wait_for([&] { return imu.read().valid; }));
  EXPECT_DOUBLE_EQ(imu.read().pitch_deg, -33.25);
  try {
    RazorImuPitchSensor missing("/nonexistent/ttyIMU", RazorImuOptions{});
    FAIL() << "opened a missing port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ttyIMU"), std::string::npos) << e.what();
  }
  RazorImuOptions bad;
  bad.stale_ms = 0.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(ArduinoDialDriver, ReadsTheFractionAndIsZeroWhenSilent) {
  Pty pty;
  ArduinoDialOptions o;
  o.stale_ms = 300.0;
  ArduinoDial dial(pty.path(), o);
  EXPECT_DOUBLE_EQ(dial.intensity(), 0.0);  // nothing received: no stimulation
  pty.write("1023\r\n");
  ASSERT_TRUE(wait_for([&] { return dial.readings() == 1u; }));
  EXPECT_DOUBLE_EQ(dial.intensity(), 1.0);
  pty.write("2000\r\n512\r\n");  // out of range: not a reading
  ASSERT_TRUE(wait_for([&] { return dial.readings() == 2u; }));
  EXPECT_DOUBLE_EQ(dial.intensity(), 512.0 / 1023.0);
  EXPECT_EQ(dial.bad_lines(), 1u);
  // a dial that stops talking must not hold its last intensity
  EXPECT_TRUE(wait_for([&] { return dial.intensity() == 0.0; }));
  EXPECT_TRUE(dial.faulted());
}

TEST(SettableDial, HoldsWhatIsSet) {
  SettableDial d(0.25);
  EXPECT_DOUBLE_EQ(d.intensity(), 0.25);
  d.set(1.5);  // stored as is; users clamp (runtime/)
  EXPECT_DOUBLE_EQ(d.intensity(), 1.5);
}

TEST(InputDeviceKinds, JoinAStimulatorAndAreOneEach) {
  const DeviceSpec s =
      parse_device_spec("rehastim1:/dev/ttyUSB0+razor_imu:/dev/ttyUSB1+arduino_dial:/dev/ttyACM0");
  EXPECT_TRUE(s.has_stimulator());
  EXPECT_TRUE(s.has_pitch_sensor());
  EXPECT_TRUE(s.has_dial());
  EXPECT_FALSE(s.has_crank());
  EXPECT_EQ(to_string(parse_device_spec("razor_imu:/dev/a,baud=57600,axis=roll")),
            "razor_imu:/dev/a,axis=roll");
  EXPECT_THROW(parse_device_spec("rehastim1:/dev/a+razor_imu:/dev/b+razor_imu:/dev/c"),
               std::invalid_argument);
  EXPECT_THROW(parse_device_spec("razor_imu:/dev/b+rehastim1:/dev/a"),
               std::invalid_argument);  // stimulator first
  EXPECT_THROW(parse_device_spec("razor_imu:/dev/b,axis=yaw"), std::invalid_argument);
  EXPECT_THROW(parse_device_spec("arduino_dial:/dev/b,full_scale=0"), std::invalid_argument);
  EXPECT_THROW(parse_device_spec("arduino_dial:/dev/b,full_scale=10.5"), std::invalid_argument);
  EXPECT_THROW(parse_device_spec("arduino_dial:/dev/b,baud=1234"), std::invalid_argument);
}

TEST(InputDeviceKinds, OpenAndSelfTestOnAPty) {
  Pty pty;
  const DeviceSpec s = parse_device_spec("razor_imu:" + pty.path());
  std::thread writer([&] {
    for (int i = 0; i < 40; ++i) {
      pty.write("#YPR=0,-7.5,0\r\n");
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  const std::vector<DeviceCheckReport> reports = run_device_check(s, DeviceCheckSettings{});
  writer.join();
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_TRUE(reports[0].passed) << reports[0].steps.back().detail;
  EXPECT_NE(reports[0].steps.back().detail.find("-7.500 deg"), std::string::npos)
      << reports[0].steps.back().detail;
  const HardwareDevices d = open_devices(s);
  EXPECT_NE(d.pitch_sensor, nullptr);
  EXPECT_EQ(d.stimulator, nullptr);
}

}  // namespace
}  // namespace fesctl::devices
