// Two processes on one PCA9685 (thrusters and gripper servo on the same board): the second one
// joins the running chip without stopping its oscillator, writes only its own channels, and a
// second one that wants another frequency is refused rather than restarting the chip.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tritonz/hardware/fake_pca9685.hpp"

namespace tritonz::hardware {
namespace {

TEST(Pca9685Sharing, FirstOpenerConfiguresASleepingChip) {
    FakePca9685Bus bus;
    Pca9685 chip(bus, FakePca9685Bus::kAddress);
    EXPECT_TRUE(chip.configured_here());
    EXPECT_EQ(bus.regs[Pca9685::kPrescale], 121);
    EXPECT_EQ(bus.regs[Pca9685::kMode1] & Pca9685::kMode1Sleep, 0);
    EXPECT_EQ(bus.sleeps, 1);
}

TEST(Pca9685Sharing, SecondProcessJoinsWithoutStoppingTheOscillator) {
    FakePca9685Bus bus;
    Pca9685 thrusters(bus, FakePca9685Bus::kAddress);
    thrusters.set_pulse_us(0, 1900);
    const auto mode1 = bus.regs[Pca9685::kMode1];
    const auto mode2 = bus.regs[Pca9685::kMode2];

    Pca9685 gripper(bus, FakePca9685Bus::kAddress);  // the manipulation process, same board
    EXPECT_FALSE(gripper.configured_here());
    EXPECT_EQ(bus.sleeps, 1) << "joining must not put the oscillator to sleep";
    EXPECT_EQ(bus.regs[Pca9685::kMode1], mode1);
    EXPECT_EQ(bus.regs[Pca9685::kMode2], mode2);
    gripper.set_pulse_us(15, 1200);
    EXPECT_EQ(bus.off_count(15), gripper.counts_for(1200));
    EXPECT_EQ(bus.off_count(0), thrusters.counts_for(1900)) << "the other process's channel is untouched";
}

TEST(Pca9685Sharing, ChipRunningAtAnotherFrequencyIsAnErrorNotARestart) {
    FakePca9685Bus bus;
    Pca9685 servo(bus, FakePca9685Bus::kAddress, 200.0);
    try {
        Pca9685 escs(bus, FakePca9685Bus::kAddress, 50.0);
        FAIL() << "joined a chip at the wrong frequency";
    } catch (const HardwareError& e) {
        EXPECT_THAT(e.what(), ::testing::HasSubstr("PCA9685 at 0x40 already runs at 197 Hz (prescale 30), not the 50 Hz configured here"));
    }
    EXPECT_EQ(bus.sleeps, 1);
    EXPECT_EQ(bus.regs[Pca9685::kPrescale], 30);
}

TEST(Pca9685Sharing, RawPulseIsWhatSetPulseWrites) {
    FakePca9685Bus bus;
    Pca9685 chip(bus, FakePca9685Bus::kAddress);
    const auto raw = chip.raw_pulse(5, 1500);
    EXPECT_EQ(raw.bytes[0], Pca9685::kLed0OnL + 20);
    chip.set_pulse_us(5, 1500);
    EXPECT_EQ(bus.off_count(5), raw.bytes[3] | (raw.bytes[4] << 8));
    EXPECT_THROW(chip.set_pulse_us(16, 1500), HardwareError);
}

}  // namespace
}  // namespace tritonz::hardware
