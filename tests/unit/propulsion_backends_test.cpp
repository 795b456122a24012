// Each real backend against a fake: a register-level PCA9685 on a fake I2C bus, and a
// temporary folder laid out like /sys/class/pwm.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <new>

#include "tritonz/common/fatal.hpp"
#include "tritonz/hardware/fake_pca9685.hpp"
#include "tritonz/propulsion/pwm_output.hpp"

namespace tritonz::propulsion {
namespace {

using hardware::FakePca9685Bus;
using hardware::LinuxI2cBus;
using hardware::Pca9685;

std::vector<ThrusterChannel> two_channels() { return {{"h_port", 0, false}, {"h_stbd", 5, true}}; }

TEST(Pca9685, InitialisesFiftyHertzAndStartsAtNeutral) {
    FakePca9685Bus bus;
    Pca9685Output out(bus, FakePca9685Bus::kAddress, two_channels());
    EXPECT_TRUE(bus.log.empty()) << bus.log.front();
    EXPECT_EQ(bus.regs[Pca9685::kPrescale], 121);  // 25 MHz / (4096 * 50 Hz) - 1
    EXPECT_EQ(bus.regs[Pca9685::kMode1] & Pca9685::kMode1Sleep, 0);
    EXPECT_NE(bus.regs[Pca9685::kMode1] & Pca9685::kMode1AutoIncrement, 0);
    EXPECT_EQ(bus.regs[Pca9685::kMode2], Pca9685::kMode2OutDrv);
    // 1500 us of a 19.99 ms period (prescale 121) is 307 counts of 4096.
    EXPECT_EQ(bus.off_count(0), 307);
    EXPECT_EQ(bus.off_count(5), 307);
    EXPECT_EQ(bus.off_count(1), 0);  // channels not ours untouched
}

TEST(Pca9685, WritesEachPulseToItsChannel) {
    FakePca9685Bus bus;
    Pca9685Output out(bus, FakePca9685Bus::kAddress, two_channels());
    out.write({1900, 1100});
    EXPECT_EQ(bus.off_count(0), out.chip().counts_for(1900));
    EXPECT_EQ(bus.off_count(5), out.chip().counts_for(1100));
    EXPECT_NEAR(out.chip().counts_for(1900), 389, 1);
    EXPECT_NEAR(out.chip().counts_for(1100), 225, 1);
    EXPECT_EQ(bus.regs[Pca9685::kLed0OnL], 0);  // pulses start at count 0
}

// Runs `body` in a forked child that installs the fatal handlers and is expected to die of
// SIGABRT; returns true when it did.
template <class Body>
bool child_dies_of_abort(Body body) {
    const pid_t pid = fork();
    if (pid == 0) {
        install_fatal_handlers("backend-test");
        body();
        std::_Exit(0);  // body did not abort: the parent sees exit 0, not SIGABRT
    }
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFSIGNALED(status) && WTERMSIG(status) == SIGABRT;
}

// A process that aborts (an assertion in Fast DDS, say) leaves a PCA9685 at its last pulses; the
// fatal handler puts the thrusters back to neutral through the open bus. The fake bus lives in
// shared memory so the parent reads what the dying child wrote.
TEST(Pca9685, AnAbortingProcessLeavesItsChannelsNeutral) {
    void* mem = mmap(nullptr, sizeof(FakePca9685Bus), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    ASSERT_NE(mem, MAP_FAILED);
    auto* bus = new (mem) FakePca9685Bus();  // never destroyed: the child's heap holds its log
    const bool aborted = child_dies_of_abort([bus] {
        Pca9685Output out(*bus, FakePca9685Bus::kAddress, two_channels());
        out.write({1900, 1100});
        std::abort();
    });
    EXPECT_TRUE(aborted);
    EXPECT_EQ(bus->off_count(0), 307);  // 1500 us
    EXPECT_EQ(bus->off_count(5), 307);
    EXPECT_EQ(bus->signal_safe_writes, 2);
    munmap(mem, sizeof(FakePca9685Bus));
}

TEST(Pca9685, FatalHookGoesWithTheOutput) {
    FakePca9685Bus bus;
    {
        Pca9685Output out(bus, FakePca9685Bus::kAddress, two_channels());
        out.write({1900, 1100});
        run_fatal_hooks();
        EXPECT_EQ(bus.off_count(0), 307);
        EXPECT_EQ(bus.signal_safe_writes, 2);
    }
    run_fatal_hooks();  // the output is gone: its hook must be too
    EXPECT_EQ(bus.signal_safe_writes, 2);
}

// After kill -9 the chip keeps running at the last pulses; `tritonz-propulsion --write-neutral`
// (ExecStopPost) opens it again: it joins the running chip without stopping its oscillator (the
// gripper's servo on the same board keeps its pulse) and writes neutral to the thrusters.
TEST(Pca9685, ReopeningAfterAKillJoinsTheRunningChipAndWritesNeutral) {
    FakePca9685Bus bus;
    {
        Pca9685Output killed(bus, FakePca9685Bus::kAddress, two_channels());
        killed.write({1900, 1100});
    }  // (a kill runs no destructor; this one writes nothing either)
    bus.regs[Pca9685::kLed0OnL + 4 * 9 + 2] = 0x40;  // another process's channel 9
    const int sleeps_before = bus.sleeps;
    Pca9685Output helper(bus, FakePca9685Bus::kAddress, two_channels());
    EXPECT_EQ(bus.off_count(0), 307);
    EXPECT_EQ(bus.off_count(5), 307);
    EXPECT_EQ(bus.sleeps, sleeps_before);  // no oscillator stop
    EXPECT_EQ(bus.off_count(9), 0x40);     // not ours: untouched
}

TEST(Pca9685, PrescaleFollowsTheDatasheetFormula) {
    EXPECT_EQ(Pca9685::prescale_for(50), 121);
    EXPECT_EQ(Pca9685::prescale_for(200), 30);
    EXPECT_EQ(Pca9685::prescale_for(1526), 3);  // the chip's maximum rate
    EXPECT_EQ(Pca9685::prescale_for(10), 255);  // clamped to the register
}

TEST(Pca9685, WrongAddressFailsAtStart) {
    FakePca9685Bus bus;
    EXPECT_THROW(Pca9685Output(bus, 0x41, two_channels()), OutputError);
}

TEST(LinuxI2cBus, MissingDeviceIsAClearError) {
    try {
        LinuxI2cBus bus("/dev/i2c-nonexistent");
        FAIL();
    } catch (const OutputError& e) {
        EXPECT_THAT(e.what(), ::testing::HasSubstr("cannot open I2C bus /dev/i2c-nonexistent"));
    }
}

class SysfsPwmTest : public ::testing::Test {
protected:
    void SetUp() override {
        chip_ = ::testing::TempDir() + "/pwmchip0_" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
        std::filesystem::remove_all(chip_);
        std::filesystem::create_directories(chip_);
        std::ofstream(chip_ + "/export");
        std::ofstream(chip_ + "/npwm") << "8\n";
        // The kernel makes pwmN on export; the fake lays out channel 0 already and 5 as the kernel would.
        for (int ch : {0, 5}) {
            std::filesystem::create_directories(chip_ + "/pwm" + std::to_string(ch));
        }
    }
    std::string read(const std::string& rel) const {
        std::ifstream in(chip_ + "/" + rel);
        std::string s;
        in >> s;
        return s;
    }
    std::string chip_;
};

TEST_F(SysfsPwmTest, SetsPeriodNeutralAndEnable) {
    SysfsPwmOutput out(chip_, two_channels());
    EXPECT_EQ(read("pwm0/period"), "20000000");
    EXPECT_EQ(read("pwm0/duty_cycle"), "1500000");
    EXPECT_EQ(read("pwm0/enable"), "1");
    EXPECT_EQ(read("pwm5/enable"), "1");
    out.write({1900, 1250});
    EXPECT_EQ(read("pwm0/duty_cycle"), "1900000");
    EXPECT_EQ(read("pwm5/duty_cycle"), "1250000");
}

TEST_F(SysfsPwmTest, EachTickRewritesTheOpenFileWhole) {
    SysfsPwmOutput out(chip_, two_channels());
    out.write({1900, 1500});
    out.write({900, 1500});  // shorter text: no tail of the old value may remain
    std::ifstream in(chip_ + "/pwm0/duty_cycle");
    const std::string whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(whole, "900000");
    // Ticks go through the descriptor opened at start, not a fresh open(O_TRUNC) each time:
    // a file put in the path's place later is not written.
    std::filesystem::remove(chip_ + "/pwm0/duty_cycle");
    std::ofstream(chip_ + "/pwm0/duty_cycle") << "untouched";
    out.write({1700, 1500});
    EXPECT_EQ(read("pwm0/duty_cycle"), "untouched");
}

TEST_F(SysfsPwmTest, AnAbortingProcessLeavesItsChannelsNeutral) {
    const std::string chip = chip_;
    const bool aborted = child_dies_of_abort([chip] {
        SysfsPwmOutput out(chip, two_channels());
        out.write({1900, 1100});
        std::abort();
    });
    EXPECT_TRUE(aborted);
    EXPECT_EQ(read("pwm0/duty_cycle"), "1500000");
    EXPECT_EQ(read("pwm5/duty_cycle"), "1500000");
}

TEST_F(SysfsPwmTest, ExportsAMissingChannelAndFailsWhenItNeverAppears) {
    std::filesystem::remove_all(chip_ + "/pwm5");
    try {
        SysfsPwmOutput out(chip_, two_channels());
        FAIL();
    } catch (const OutputError& e) {
        EXPECT_THAT(e.what(), ::testing::HasSubstr("pwm5 did not appear after export"));
    }
    EXPECT_EQ(read("export"), "5");  // it asked the kernel for the channel
}

TEST(SysfsPwm, MissingChipIsAClearError) {
    try {
        SysfsPwmOutput out("/sys/class/pwm/pwmchip99", two_channels());
        FAIL();
    } catch (const OutputError& e) {
        EXPECT_THAT(e.what(), ::testing::HasSubstr("PWM chip /sys/class/pwm/pwmchip99 not found"));
    }
}

TEST(OutputConfig, BackendIsChosenInConfig) {
    const auto root = ConfigSection::from_string("backend: pca9685\npca9685: {device: /dev/i2c-7, address: 0x41}\n", "p.yaml");
    const auto c = load_output_config(root);
    EXPECT_EQ(c.backend, "pca9685");
    EXPECT_EQ(c.i2c_device, "/dev/i2c-7");
    EXPECT_EQ(c.i2c_address, 0x41);
    EXPECT_THROW(load_output_config(ConfigSection::from_string("backend: serial\n", "p.yaml")), ConfigError);
    EXPECT_THROW(make_output(c, two_channels(), PwmRange{}), OutputError);  // no /dev/i2c-7 here
    OutputConfig sim;
    EXPECT_EQ(make_output(sim, two_channels(), PwmRange{}).output->name(), "sim");
}

}  // namespace
}  // namespace tritonz::propulsion

// The mcu backend: Thrusters frames on a real pseudo-terminal, read back as the board would.
#include "tritonz/hardware/serial_port.hpp"
#include "tritonz/propulsion/mcu_output.hpp"

namespace tritonz::propulsion {
namespace {

std::vector<ThrusterChannel> six_channels() {
    std::vector<ThrusterChannel> c;
    for (int i = 0; i < 6; ++i) {
        c.push_back({"t" + std::to_string(i), i, false});
    }
    return c;
}

std::vector<serial::ThrustersMsg> board_reads(hardware::PseudoTerminal& pty) {
    std::vector<serial::ThrustersMsg> out;
    serial::FrameDecoder d;
    std::array<std::uint8_t, 1024> buf;
    for (std::size_t n; (n = pty.read_some(buf, std::chrono::milliseconds(50))) > 0;) {
        d.feed(std::span(buf).first(n), [&](const serial::Frame& f) {
            if (auto m = serial::parse_as<serial::ThrustersMsg>(f)) {
                out.push_back(*m);
            }
        });
    }
    EXPECT_EQ(d.stats().rejected(), 0u);
    return out;
}

TEST(McuOutput, NeutralOnOpenThenAFramePerWriteThenNeutralOnClose) {
    const std::string link = testing::TempDir() + "/tritonz-mcu-" + std::to_string(getpid());
    hardware::PseudoTerminal pty(link);
    McuConfig c;
    c.device = link;
    {
        McuOutput out(c, six_channels(), PwmRange{});
        out.write({1700, 1300, 1500, 1500, 1500, 1900});
        const auto frames = board_reads(pty);
        ASSERT_EQ(frames.size(), 2u);
        EXPECT_EQ(frames[0].count, 6);
        EXPECT_EQ(frames[0].pulse_us[0], 1500);
        EXPECT_EQ(frames[1].pulse_us[0], 1700);
        EXPECT_EQ(frames[1].pulse_us[1], 1300);
        EXPECT_EQ(frames[1].pulse_us[5], 1900);
        EXPECT_EQ(frames[1].pulse_us[6], 0);
        EXPECT_EQ(frames[1].relays, 0);
    }
    const auto last = board_reads(pty);
    ASSERT_EQ(last.size(), 1u);
    EXPECT_EQ(last[0].pulse_us[0], 1500);
}

TEST(McuOutput, MissingBoardIsAnOutputErrorNamingTheDevice) {
    McuConfig c;
    c.device = "/nonexistent/ttyACM9";
    try {
        McuOutput out(c, six_channels(), PwmRange{});
        FAIL() << "opened a missing device";
    } catch (const OutputError& e) {
        EXPECT_THAT(e.what(), testing::HasSubstr("/nonexistent/ttyACM9"));
    }
}

TEST(McuFrameMapper, OneWayEscsGetTheMagnitudeAndARelayThatFlipsOnlyAtStop) {
    McuConfig c;
    c.relays = true;
    McuFrameMapper m(six_channels(), PwmRange{}, c);
    EXPECT_EQ(m.neutral().pulse_us[0], 1000);  // one-way stopped
    auto f = m.map({1700, 1500, 1500, 1500, 1500, 1500});  // half ahead
    EXPECT_EQ(f.pulse_us[0], 1500);
    EXPECT_EQ(f.relays, 0);
    f = m.map({1300, 1500, 1500, 1500, 1500, 1500});  // half astern: stop, flip the relay ...
    EXPECT_EQ(f.pulse_us[0], 1000);
    EXPECT_EQ(f.relays, 0b1);
    f = m.map({1300, 1500, 1500, 1500, 1500, 1500});  // ... then drive
    EXPECT_EQ(f.pulse_us[0], 1500);
    EXPECT_EQ(f.relays, 0b1);
    f = m.map({1100, 1500, 1500, 1500, 1500, 1900});  // full astern; another motor full ahead
    EXPECT_EQ(f.pulse_us[0], 2000);
    EXPECT_EQ(f.pulse_us[5], 2000);
    EXPECT_EQ(f.relays, 0b1);
    f = m.map({1500, 1500, 1500, 1500, 1500, 1500});  // stopped: the relay stays, nothing switches
    EXPECT_EQ(f.pulse_us[0], 1000);
    EXPECT_EQ(f.relays, 0b1);
}

TEST(McuFrameMapper, RejectsAChannelTheBoardDoesNotHave) {
    auto channels = six_channels();
    channels[5].channel = 8;
    EXPECT_THROW(McuFrameMapper(channels, PwmRange{}, McuConfig{}), OutputError);
}

}  // namespace
}  // namespace tritonz::propulsion
