// SDL2's GameController path as tritonz teleop --gamepad reads it, on SDL's virtual pad: the
// values, the buttons and the unplugging that reach GamepadPilot.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "gamepad_sdl.hpp"

namespace tritonz::cli {
namespace {

SdlGamepad::Poll poll_until_report(SdlGamepad& pad) {
    for (int i = 0; i < 20; ++i) {
        auto p = pad.poll();
        if (p.report) {
            return p;
        }
    }
    return {};
}

TEST(SdlGamepad, TheVirtualPadReadsAsAGameController) {
    SdlGamepad pad("TritonZ virtual");  // not a real pad this machine may have
    EXPECT_FALSE(pad.poll().report);
    ASSERT_TRUE(pad.attach_virtual()) << SDL_GetError();
    auto p = poll_until_report(pad);
    ASSERT_TRUE(p.report);
    ASSERT_TRUE(p.opened);
    EXPECT_NE(p.opened->find("TritonZ virtual pad (index "), std::string::npos) << *p.opened;
    for (double v : p.report->axes) {
        EXPECT_EQ(v, 0.0);  // sticks centred, triggers at rest
    }
    pad.set_virtual_axis(3, -0.5);  // righty half up
    pad.set_virtual_axis(0, 1.0);
    pad.set_virtual_axis(5, 1.0);   // right trigger full
    pad.set_virtual_button(6, true);  // start
    p = pad.poll();
    ASSERT_TRUE(p.report);
    EXPECT_NEAR(p.report->axes[3], -0.5, 1.0 / 32767);
    EXPECT_DOUBLE_EQ(p.report->axes[0], 1.0);
    EXPECT_NEAR(p.report->axes[5], 1.0, 1.0 / 32767);
    EXPECT_NEAR(p.report->axes[4], 0.0, 1.0 / 32767);
    EXPECT_TRUE(p.report->buttons[6]);
    EXPECT_FALSE(p.report->buttons[0]);
    pad.detach_virtual();
    p = pad.poll();
    EXPECT_FALSE(p.report);
    ASSERT_TRUE(p.lost);
    EXPECT_EQ(*p.lost, "unplugged");
}

TEST(SdlGamepad, APadIsChosenByIndexOrName) {
    {
        SdlGamepad pad("virtual");
        ASSERT_TRUE(pad.attach_virtual());
        EXPECT_TRUE(poll_until_report(pad).report);
    }
    {
        SdlGamepad pad("xbox");
        ASSERT_TRUE(pad.attach_virtual());
        EXPECT_FALSE(poll_until_report(pad).report);
        EXPECT_EQ(pad.wanted_text(), "a gamepad named like 'xbox'");
    }
    {
        SdlGamepad probe("");
        ASSERT_TRUE(probe.attach_virtual());
        const int virtual_index = SDL_NumJoysticks() - 1;
        probe.detach_virtual();
        SdlGamepad by_index(std::to_string(virtual_index));
        ASSERT_TRUE(by_index.attach_virtual());
        EXPECT_TRUE(poll_until_report(by_index).report);
        EXPECT_EQ(by_index.wanted_text(), "the gamepad at index " + std::to_string(virtual_index));
    }
    {
        SdlGamepad pad("99999999999999999999");  // no such index, and not a crash
        ASSERT_TRUE(pad.attach_virtual());
        EXPECT_FALSE(poll_until_report(pad).report);
    }
}

TEST(VirtualPadScript, LinesDriveThePadAndBadOnesAreNamed) {
    const auto path = std::filesystem::temp_directory_path() / ("pad-script-" + std::to_string(::getpid()));
    std::ofstream(path) << "axis righty -0.25\nbutton start 1\naxis stick 1\naxis lefty nan\n";
    SdlGamepad pad("TritonZ virtual");
    ASSERT_TRUE(pad.attach_virtual());
    VirtualPadScript script(path.string());
    const auto refused = script.apply(pad);
    ASSERT_EQ(refused.size(), 2u);
    EXPECT_EQ(refused[0], "virtual pad: cannot read 'axis stick 1' (axis NAME VALUE | button NAME 0|1 | attach | detach)");
    const auto p = poll_until_report(pad);
    ASSERT_TRUE(p.report);
    EXPECT_NEAR(p.report->axes[3], -0.25, 1.0 / 32767);
    EXPECT_TRUE(p.report->buttons[6]);
    // A press and its release in one batch: the release waits for the next poll, so SDL sees the press.
    std::ofstream(path, std::ios::app) << "button a 1\nbutton a 0\n";
    EXPECT_TRUE(script.apply(pad).empty());
    auto q = pad.poll();
    ASSERT_TRUE(q.report);
    EXPECT_TRUE(q.report->buttons[0]);
    EXPECT_TRUE(script.apply(pad).empty());
    q = pad.poll();
    EXPECT_FALSE(q.report->buttons[0]);
    std::ofstream(path, std::ios::app) << "detach\n";
    EXPECT_TRUE(script.apply(pad).empty());
    EXPECT_TRUE(pad.poll().lost);
    std::filesystem::remove(path);
}

}  // namespace
}  // namespace tritonz::cli
