// tritonz doctor (tools/tritonz/doctor.hpp) against a fake board: the devices the configs name
// are asked where the services would look, each problem gets its line and what to do about it,
// and the keys are checked as the services check them.
#include "doctor.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "keys_maker.hpp"

namespace tritonz::cli {
namespace {

namespace fs = std::filesystem;

// A board with a set of answering I2C addresses, GPIO chips with line counts and holders, serial
// ports and cameras; everything else is missing. It records what it was asked.
class FakeBoard final : public DeviceProbe {
public:
    std::map<std::string, std::vector<int>> i2c_answering;  // bus -> addresses
    std::map<std::string, unsigned> gpio_lines;              // chip -> line count
    std::map<std::pair<std::string, unsigned>, std::string> gpio_held;
    std::map<std::string, ProbeResult> serial_ports;
    std::map<std::string, ProbeResult> cameras;
    std::vector<std::string> asked;

    ProbeResult i2c(const std::string& bus, std::uint8_t address) override {
        asked.push_back("i2c " + bus + " " + std::to_string(address));
        const auto it = i2c_answering.find(bus);
        if (it == i2c_answering.end()) return {ProbeProblem::Missing, "No such file or directory"};
        for (const int a : it->second) {
            if (a == address) return {};
        }
        return {ProbeProblem::NoAnswer, "Remote I/O error"};
    }
    ProbeResult gpio_line(const std::string& chip, unsigned line) override {
        asked.push_back("gpio " + chip + " " + std::to_string(line));
        const auto it = gpio_lines.find(chip);
        if (it == gpio_lines.end()) return {ProbeProblem::Missing, ""};
        if (line >= it->second) return {ProbeProblem::NoSuchLine, chip + " has " + std::to_string(it->second) + " lines"};
        if (const auto h = gpio_held.find({chip, line}); h != gpio_held.end()) return {ProbeProblem::Busy, h->second};
        return {};
    }
    ProbeResult serial(const std::string& path) override {
        asked.push_back("serial " + path);
        const auto it = serial_ports.find(path);
        return it == serial_ports.end() ? ProbeResult{ProbeProblem::Missing, ""} : it->second;
    }
    ProbeResult pwm_chip(const std::string& chip, int) override {
        asked.push_back("pwm " + chip);
        return {ProbeProblem::Missing, ""};
    }
    ProbeResult camera(const std::string& device) override {
        asked.push_back("camera " + device);
        const auto it = cameras.find(device);
        return it == cameras.end() ? ProbeResult{ProbeProblem::Missing, ""} : it->second;
    }
    ProbeResult file(const std::string& path) override { return fs::exists(path) ? ProbeResult{} : ProbeResult{ProbeProblem::Missing, ""}; }
};

class Doctor : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::path(::testing::TempDir()) / ("doctor." + std::to_string(::getpid()) + "." +
                                                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        input_.config_dir = dir_.string();
        input_.clock = {true, 1798761600};  // 2027-01-01
    }
    void TearDown() override { fs::remove_all(dir_); }
    void config(const std::string& service, const std::string& text) { std::ofstream(dir_ / (service + ".yaml")) << text; }
    // The finding about `subject` whose text contains `part`, or a failure listing them all.
    const Finding* line(const std::string& subject, const std::string& part) {
        for (const auto& f : findings_) {
            if (f.subject == subject && f.text.find(part) != std::string::npos) return &f;
        }
        ADD_FAILURE() << "no " << subject << " finding with '" << part << "' in:\n" << render_findings(findings_);
        return nullptr;
    }
    void run() { findings_ = run_doctor(input_, board_); }

    fs::path dir_;
    DoctorInput input_;
    FakeBoard board_;
    std::vector<Finding> findings_;
};

TEST_F(Doctor, TheSimulatorsConfigsHaveNoDeviceAndPass) {
    for (const auto* s : {"propulsion", "manipulation", "sensing", "video"}) config(s, "backend: sim\n");
    board_.serial_ports["/dev/ttyUSB0"] = {};
    config("gateway", "radio:\n  device: /dev/ttyUSB0\n");
    run();
    EXPECT_FALSE(any_failed(findings_)) << render_findings(findings_);
    const auto* f = line("propulsion", "backend sim: no device to check");
    ASSERT_TRUE(f);
    EXPECT_EQ(f->verdict, Verdict::Note);
    EXPECT_EQ(line("gateway", "the handheld's radio on /dev/ttyUSB0: opens")->verdict, Verdict::Ok);
    // Nothing but the radio was asked.
    EXPECT_EQ(board_.asked, std::vector<std::string>{"serial /dev/ttyUSB0"});
}

TEST_F(Doctor, APca9685ThatAnswersAndOneAtTheWrongAddress) {
    board_.i2c_answering["/dev/i2c-1"] = {0x40};
    config("propulsion", "backend: pca9685\npca9685:\n  device: /dev/i2c-1\n  address: 0x40\n");
    config("manipulation", "backend: pca9685\npca9685:\n  device: /dev/i2c-1\n  address: 0x41\n");
    run();
    EXPECT_EQ(line("propulsion", "PCA9685 at 0x40 on /dev/i2c-1: answers")->verdict, Verdict::Ok);
    const auto* wrong = line("manipulation", "PCA9685 at 0x41 on /dev/i2c-1: nothing answers at 0x41");
    ASSERT_TRUE(wrong);
    EXPECT_EQ(wrong->verdict, Verdict::Fail);
    EXPECT_NE(wrong->text.find("`i2cdetect -y 1`"), std::string::npos) << wrong->text;
    EXPECT_TRUE(any_failed(findings_));
}

TEST_F(Doctor, AMissingBusSaysHowToEnableI2c) {
    config("propulsion", "backend: pca9685\npca9685:\n  device: /dev/i2c-1\n");
    run();
    const auto* f = line("propulsion", "PCA9685 at 0x40 on /dev/i2c-1: no /dev/i2c-1: enable I2C");
    ASSERT_TRUE(f);
    EXPECT_EQ(f->verdict, Verdict::Fail);
    EXPECT_NE(f->text.find("raspi-config nonint do_i2c 0"), std::string::npos);
}

TEST_F(Doctor, SensingOnLinuxAsksEachChipAndLine) {
    board_.i2c_answering["/dev/i2c-1"] = {0x48, 0x76};  // ADS1115 and MS5837; no BNO055
    board_.gpio_lines["gpiochip0"] = 54;
    board_.gpio_held[{"gpiochip0", 17}] = "w1-gpio";
    config("sensing", "backend: linux\ngpio:\n  chip: gpiochip0\n  dht11_line: 4\n  leak_line: 17\n");
    run();
    EXPECT_EQ(line("sensing", "DHT11 on gpiochip0 line 4: free")->verdict, Verdict::Ok);
    EXPECT_EQ(line("sensing", "leak probe on gpiochip0 line 17: in use by 'w1-gpio'")->verdict, Verdict::Fail);
    EXPECT_EQ(line("sensing", "ADS1115 (battery) at 0x48 on /dev/i2c-1: answers")->verdict, Verdict::Ok);
    EXPECT_EQ(line("sensing", "MS5837 (depth) at 0x76 on /dev/i2c-1: answers")->verdict, Verdict::Ok);
    EXPECT_EQ(line("sensing", "BNO055 (attitude) at 0x28 on /dev/i2c-1: nothing answers")->verdict, Verdict::Fail);
}

TEST_F(Doctor, ALineTheChipHasNotAndALineTheServiceHolds) {
    board_.i2c_answering["/dev/i2c-1"] = {0x48, 0x76, 0x28};
    board_.gpio_lines["gpiochip0"] = 54;
    board_.gpio_held[{"gpiochip0", 4}] = "tritonz-sensing";
    config("sensing", "backend: linux\ngpio:\n  dht11_line: 4\n  leak_line: 60\n");
    run();
    EXPECT_EQ(line("sensing", "DHT11 on gpiochip0 line 4: held by tritonz-sensing (running)")->verdict, Verdict::Ok);
    EXPECT_EQ(line("sensing", "leak probe on gpiochip0 line 60: gpiochip0 has 54 lines")->verdict, Verdict::Fail);
}

TEST_F(Doctor, SerialPortsAndCamera) {
    board_.serial_ports["/dev/ttyACM0"] = {ProbeProblem::NoPermission, "Permission denied"};
    board_.cameras["/dev/video0"] = {ProbeProblem::WrongKind, "bcm2835-codec-decode, driver bcm2835-codec: cannot capture"};
    config("propulsion", "backend: mcu\nmcu:\n  device: /dev/ttyACM0\n");
    config("video", "backend: v4l2\ndevice: /dev/video0\n");
    config("gateway", "radio:\n  device: /dev/ttyUSB7\n");
    run();
    EXPECT_NE(line("propulsion", "the I/O board on /dev/ttyACM0: Permission denied: run as root or in group dialout"), nullptr);
    EXPECT_NE(line("video", "camera /dev/video0: bcm2835-codec-decode, driver bcm2835-codec: cannot capture"), nullptr);
    // The gateway runs without its radio (degraded): a warning, not a failure.
    EXPECT_EQ(line("gateway", "the handheld's radio on /dev/ttyUSB7: not there (the service runs degraded without it): plug it in")
                  ->verdict,
              Verdict::Warn);
    EXPECT_EQ(line("propulsion", "the I/O board on /dev/ttyACM0")->verdict, Verdict::Fail);
}

TEST_F(Doctor, ABrokenConfigIsAFindingNamingFileAndLine) {
    config("sensing", "backend: linux\ngpio:\n  dht11_line: 4\n  leak_line: 4\n");
    config("propulsion", "backend: pca9686\n");
    run();
    EXPECT_EQ(line("sensing", "sensing.yaml:4")->verdict, Verdict::Fail);
    EXPECT_NE(line("sensing", "the DHT11 and the leak probe need lines of their own"), nullptr);
    EXPECT_EQ(line("propulsion", "propulsion.yaml:1")->verdict, Verdict::Fail);
}

TEST_F(Doctor, AConfigNotThereIsNotedNotFailed) {
    run();
    EXPECT_FALSE(any_failed(findings_)) << render_findings(findings_);
    EXPECT_EQ(line("propulsion", "propulsion.yaml: no such file, not checked")->verdict, Verdict::Note);
}

TEST_F(Doctor, ClockDataSpaceAndProfile) {
    input_.clock = {false, 1798761600};
    input_.dds.vehicle = "rov";
    input_.dds.profiles_file = "tether";
    run();
    const auto* clock = line("clock", "2027-01-01 00:00:00 UTC, not synchronised");
    ASSERT_TRUE(clock);
    EXPECT_EQ(clock->verdict, Verdict::Warn);
    EXPECT_NE(line("dds", "vehicle 'rov', domain 0, profile tether, peers none"), nullptr);
    EXPECT_EQ(line("dds", "profile tether with no peers")->verdict, Verdict::Fail);

    input_.dds.peers = {"192.168.2.1"};
    input_.clock.synchronised = true;
    run();
    EXPECT_EQ(line("clock", "synchronised (NTP)")->verdict, Verdict::Ok);
    EXPECT_NE(line("dds", "peers 192.168.2.1"), nullptr);
}

TEST_F(Doctor, KeysValidExpiringExpiredAndMismatched) {
    const auto now = std::time(nullptr);
    input_.clock = {true, now};
    KeysRequest good;
    good.out_dir = (dir_ / "keys").string();
    good.nodes = {"vehicle", "gateway"};
    make_keys(good);
    input_.dds.keys_dir = good.out_dir;
    run();
    EXPECT_EQ(line("keys", "node vehicle: valid until")->verdict, Verdict::Ok);
    EXPECT_EQ(line("keys", "node gateway: valid until")->verdict, Verdict::Ok);

    KeysRequest soon = good;
    soon.out_dir = (dir_ / "soon").string();
    soon.nodes = {"vehicle"};
    soon.days = 10;
    make_keys(soon);
    input_.dds.keys_dir = soon.out_dir;
    run();
    EXPECT_EQ(line("keys", "node vehicle: valid, but only until")->verdict, Verdict::Warn);

    KeysRequest old = soon;
    old.out_dir = (dir_ / "old").string();
    old.not_before = now - 400 * 86400;
    old.days = 1;
    make_keys(old);
    input_.dds.keys_dir = old.out_dir;
    run();
    EXPECT_EQ(line("keys", "node vehicle: identity certificate")->verdict, Verdict::Fail);
    EXPECT_NE(line("keys", "expired on"), nullptr);

    // A key from another directory beside this certificate: the services would never authenticate.
    fs::copy_file(fs::path(good.out_dir) / "gateway" / "key.pem", fs::path(good.out_dir) / "vehicle" / "key.pem",
                  fs::copy_options::overwrite_existing);
    input_.dds.keys_dir = good.out_dir;
    input_.dds.node = "vehicle";
    run();
    EXPECT_EQ(line("keys", "is not the key of")->verdict, Verdict::Fail);
}

TEST_F(Doctor, NoKeysIsSaidAKeysDirectoryNotThereFails) {
    run();
    EXPECT_EQ(line("keys", "DDS Security off")->verdict, Verdict::Note);
    input_.dds.keys_dir = (dir_ / "nowhere").string();
    run();
    EXPECT_EQ(line("keys", "nowhere: no such directory")->verdict, Verdict::Fail);
}

TEST(DoctorRender, OneLineEachTaggedAndAligned) {
    const std::string out = render_findings({{Verdict::Ok, "propulsion", "PCA9685 at 0x40 on /dev/i2c-1: answers"},
                                             {Verdict::Fail, "keys", "node vehicle: expired"},
                                             {Verdict::Warn, "clock", "not synchronised"},
                                             {Verdict::Note, "dds", "vehicle 'rov'"}});
    EXPECT_EQ(out,
              "ok    propulsion    PCA9685 at 0x40 on /dev/i2c-1: answers\n"
              "FAIL  keys          node vehicle: expired\n"
              "WARN  clock         not synchronised\n"
              "-     dds           vehicle 'rov'\n");
}

}  // namespace
}  // namespace tritonz::cli
