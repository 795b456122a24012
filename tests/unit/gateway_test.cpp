// The gateway's logic without a radio: the button map, link quality, the LCD layout, and the
// handheld emulator's script.
#include <gtest/gtest.h>

#include <functional>

#include "handheld_script.hpp"
#include "tritonz/gateway/handheld_mapping.hpp"
#include "tritonz/gateway/handheld_receiver.hpp"
#include "tritonz/gateway/lcd_layout.hpp"
#include "tritonz/gateway/link_quality.hpp"

using namespace tritonz;
using namespace tritonz::gateway;
using namespace std::chrono_literals;

namespace {
std::uint16_t bit(ButtonAction a, const MappingConfig& m = default_mapping()) {
    return static_cast<std::uint16_t>(1U << m.bit[static_cast<std::size_t>(a)]);
}
}  // namespace

TEST(HandheldMapping, ButtonsAreFullDemandOnTheirAxisAndOppositesCancel) {
    HandheldMapping m(default_mapping());
    auto in = m.translate(bit(ButtonAction::Forward) | bit(ButtonAction::YawRight) | bit(ButtonAction::Up));
    EXPECT_EQ(in.surge, 1.0f);
    EXPECT_EQ(in.yaw, 1.0f);
    EXPECT_EQ(in.heave, -1.0f);  // + is down
    EXPECT_EQ(in.sway, 0.0f);
    EXPECT_FLOAT_EQ(in.gain, 0.5f);
    in = m.translate(bit(ButtonAction::Forward) | bit(ButtonAction::Back) | bit(ButtonAction::Port));
    EXPECT_EQ(in.surge, 0.0f);
    EXPECT_EQ(in.sway, -1.0f);
}

TEST(HandheldMapping, ArmDisarmAndGainAreEdgesNotLevels) {
    HandheldMapping m(default_mapping());
    m.translate(0);
    auto in = m.translate(bit(ButtonAction::Arm));
    EXPECT_TRUE(in.arm);
    in = m.translate(bit(ButtonAction::Arm));  // still held: not a second request
    EXPECT_FALSE(in.arm);
    in = m.translate(bit(ButtonAction::Arm) | bit(ButtonAction::Disarm));
    EXPECT_TRUE(in.disarm);
    EXPECT_FALSE(in.arm);
    m.translate(0);
    in = m.translate(bit(ButtonAction::GainUp));
    EXPECT_TRUE(in.gain_changed);
    EXPECT_FLOAT_EQ(in.gain, 0.6f);
    for (int i = 0; i < 10; ++i) {
        m.translate(0);
        in = m.translate(bit(ButtonAction::GainUp));
    }
    EXPECT_FLOAT_EQ(in.gain, 1.0f);
    for (int i = 0; i < 20; ++i) {
        m.translate(0);
        in = m.translate(bit(ButtonAction::GainDown));
    }
    EXPECT_FLOAT_EQ(in.gain, 0.1f);  // the configured minimum, never 0
}

TEST(HandheldMapping, AButtonHeldAcrossALinkLossIsNotAPress) {
    HandheldMapping m(default_mapping());
    // The very first frame, and the first after start_afresh, may show the arm button down: it
    // was pressed before we could see it, so it does not arm.
    EXPECT_FALSE(m.translate(bit(ButtonAction::Arm)).arm);
    m.translate(0);
    m.translate(bit(ButtonAction::Arm));
    m.start_afresh();
    EXPECT_FALSE(m.translate(bit(ButtonAction::Arm)).arm);
    EXPECT_FALSE(m.translate(bit(ButtonAction::Disarm) | bit(ButtonAction::Arm)).arm);
}

TEST(HandheldMapping, GripperIsPressAndHoldWithAStopOnRelease) {
    HandheldMapping m(default_mapping());
    m.translate(0);
    EXPECT_EQ(m.translate(bit(ButtonAction::GripperClose)).gripper, GripperDrive::Close);
    EXPECT_EQ(m.translate(bit(ButtonAction::GripperClose)).gripper, GripperDrive::Close);
    EXPECT_EQ(m.translate(0).gripper, GripperDrive::Stop);
    EXPECT_EQ(m.translate(0).gripper, GripperDrive::None);  // once, not for ever
    EXPECT_EQ(m.translate(bit(ButtonAction::GripperOpen) | bit(ButtonAction::GripperClose)).gripper, GripperDrive::Stop);
}

TEST(HandheldMapping, ConfigRemapsAndRejectsTwoActionsOnOneButton) {
    auto c = load_mapping(ConfigSection::from_string("buttons: {forward: 15, back: -1}\ngain: {start: 0.3}"));
    HandheldMapping m(c);
    EXPECT_EQ(m.translate(1U << 15).surge, 1.0f);
    EXPECT_EQ(m.translate(1U << 1).surge, 0.0f);  // back is unmapped; bit 1 is nothing now
    EXPECT_FLOAT_EQ(m.translate(0).gain, 0.3f);
    EXPECT_THROW(load_mapping(ConfigSection::from_string("buttons: {forward: 3}")), ConfigError);  // 3 is starboard
    EXPECT_THROW(load_mapping(ConfigSection::from_string("buttons: {forward: 16}")), ConfigError);
    EXPECT_THROW(load_mapping(ConfigSection::from_string("gain: {start: 0.05, min: 0.1}")), ConfigError);
}

TEST(LinkQuality, LossFromGapsOverTheWindow) {
    LinkQuality q(5s, 300ms);
    TimePoint t{0};
    auto s = q.snapshot(t);
    EXPECT_FALSE(s.connected);
    EXPECT_EQ(s.quality_pct(), 0);
    // 20 Hz, every fifth packet lost: 20 % loss.
    std::uint16_t seq = 0;
    for (int i = 0; i < 100; ++i) {
        ++seq;
        t += 50ms;
        if (i % 5 != 4) {
            q.on_frame(t, seq, 7, -60);
        }
    }
    s = q.snapshot(t);
    EXPECT_TRUE(s.connected);
    EXPECT_NEAR(s.loss_pct, 19.2, 0.1);  // 19 lost of 99: the 20th loss is not revealed yet
    EXPECT_EQ(s.quality_pct(), 81);
    EXPECT_EQ(s.rssi_dbm, -60);
    EXPECT_EQ(s.frames_received, 80u);
    EXPECT_EQ(s.frames_lost, 19u);  // the last loss has no later frame to reveal it yet
    // Then a clean 5.5 s: the window forgets the losses.
    for (int i = 0; i < 110; ++i) {
        t += 50ms;
        q.on_frame(t, ++seq, 7, -50);
    }
    EXPECT_NEAR(q.snapshot(t).loss_pct, 0.0, 1e-9);
    // Silent past the timeout: disconnected, and that is 100 % loss, not the last good figure.
    t += 400ms;
    s = q.snapshot(t);
    EXPECT_FALSE(s.connected);
    EXPECT_EQ(s.loss_pct, 100.0);
    ASSERT_TRUE(s.last_frame_age);
    EXPECT_EQ(*s.last_frame_age, 400ms);
}

TEST(LinkQuality, DuplicatesAndReplaysAreNotActedOnAndNotReceived) {
    LinkQuality q(5s, 300ms);
    TimePoint t{0};
    EXPECT_TRUE(q.on_frame(t, 10, 7, std::nullopt).act);
    EXPECT_TRUE(q.on_frame(t + 50ms, 11, 7, std::nullopt).act);
    EXPECT_FALSE(q.on_frame(t + 60ms, 11, 7, std::nullopt).act);
    EXPECT_FALSE(q.on_frame(t + 70ms, 5, 7, std::nullopt).act);
    const auto s = q.snapshot(t + 100ms);
    EXPECT_EQ(s.frames_received, 2u);
    EXPECT_EQ(s.old_frames, 2u);
    q.on_reopen();
    EXPECT_TRUE(q.on_frame(t + 200ms, 1, 7, std::nullopt).act);  // the count restarts with the port
}

// PROTOCOL.md, "Starting afresh": each way a connection begins, and only those.
TEST(LinkQuality, FreshStartOnFirstFrameReopenSilenceRebootAndSequenceRestartOnly) {
    using F = FreshStart;
    LinkQuality q(5s, 300ms);
    TimePoint t{0};
    std::uint16_t seq = 0;
    const auto next = [&](Duration after, std::uint8_t boot = 7) { return q.on_frame(t += after, ++seq, boot, -60).fresh_start; };
    EXPECT_EQ(next(50ms), F::FirstFrame);
    EXPECT_EQ(next(50ms), F::None);
    seq += 20;  // 20 lost over 1.05 s without a frame: a silence
    EXPECT_EQ(next(1050ms), F::AfterSilence);
    seq += 20;  // the same gap arriving within the timeout (frames lost, not a silence)
    EXPECT_EQ(next(250ms), F::None);
    EXPECT_EQ(next(300ms), F::None);  // exactly the timeout is still connected
    q.on_reopen();
    EXPECT_EQ(next(50ms), F::PortReopened);
    // A reboot: a new boot id and the count from 1, which the sequence alone would call old
    // (45 behind the newest) and ignore for 2.3 s.
    seq = 0;
    EXPECT_EQ(next(50ms, 8), F::HandheldRebooted);
    EXPECT_EQ(next(50ms, 8), F::None);
    seq += 5000;  // no rule fits: the sender restarted its count
    EXPECT_EQ(next(50ms, 8), F::SequenceRestarted);
    EXPECT_EQ(q.snapshot(t).reboots, 2u);
}

TEST(LinkQuality, WithoutABootIdARebootWithinTheOldWindowIsIgnoredUntilItsCountCatchesUp) {
    // The documented limit of a handheld that sends boot id 0.
    LinkQuality q(5s, 300ms);
    TimePoint t{0};
    for (std::uint16_t seq = 1; seq <= 100; ++seq) {
        q.on_frame(t += 50ms, seq, 0, std::nullopt);
    }
    EXPECT_FALSE(q.on_frame(t += 50ms, 1, 0, std::nullopt).act);  // rebooted, counting from 1 again
    EXPECT_TRUE(q.on_frame(t += 50ms, 101, 0, std::nullopt).act);
}

// One rule for the buttons, whatever began the connection: the first frame is a baseline (an arm
// held through it is not a press, a release then a press arms), movement acts at once, and the
// gain is back at its start.
TEST(HandheldReceiver, EveryFreshStartIsABaselineForEdgesAndResetsTheGain) {
    using F = FreshStart;
    const std::uint16_t arm = bit(ButtonAction::Arm), fwd = bit(ButtonAction::Forward), up = bit(ButtonAction::GainUp);
    struct Cause {
        const char* name;
        F expected;
        std::function<void(HandheldReceiver&, TimePoint&, std::uint16_t&, std::uint8_t&)> begin;
    };
    const std::vector<Cause> causes{
        {"first frame", F::FirstFrame, [](auto&, auto&, auto&, auto&) {}},
        {"reopen", F::PortReopened, [](auto& r, auto&, auto&, auto&) { r.on_reopen(); }},
        {"silence", F::AfterSilence, [](auto&, auto& t, auto&, auto&) { t += 1s; }},
        {"reboot", F::HandheldRebooted, [](auto&, auto&, auto& seq, auto& boot) {
             seq = 0;
             ++boot;
         }},
        {"sequence restart", F::SequenceRestarted, [](auto&, auto&, auto& seq, auto&) { seq += 30000; }},
    };
    for (const auto& cause : causes) {
        SCOPED_TRACE(cause.name);
        HandheldReceiver r(default_mapping(), 5s, 300ms);
        TimePoint t{0};
        std::uint16_t seq = 0;
        std::uint8_t boot = 3;
        const auto frame = [&](std::uint16_t buttons) {
            t += 50ms;
            return r.on_buttons(t, ++seq, serial::ButtonsMsg{buttons, -60, boot});
        };
        if (cause.expected != F::FirstFrame) {
            frame(0);
            frame(up);  // gain 0.6
            frame(0);
            ASSERT_NEAR(r.gain(), 0.6, 1e-9);
        }
        cause.begin(r, t, seq, boot);
        auto got = frame(arm | fwd);  // arm held (and forward) through whatever began this
        ASSERT_TRUE(got);
        EXPECT_EQ(got->fresh_start, cause.expected);
        EXPECT_FALSE(got->intent.arm);
        EXPECT_EQ(got->intent.surge, 1.0f);  // movement acts at once
        EXPECT_FLOAT_EQ(got->intent.gain, 0.5f);
        EXPECT_FALSE(frame(arm)->intent.arm);  // still held
        frame(0);
        EXPECT_TRUE(frame(arm)->intent.arm);   // released, then pressed
    }
}

TEST(LcdLayout, TheNavigationPageShowsDepthAndHeadingAndTheStateNamesTheHold) {
    LcdInputs in;
    in.propulsion_heard = true;
    in.armed = true;
    in.pilot = "HND";
    in.link_quality_pct = 98;
    in.hold = "DH";
    in.depth_m = 1.234;
    in.heading_deg = 45;
    in.navigation_page = true;
    auto l = lay_out_lcd(in);
    EXPECT_EQ(l.line1, "D 1.23m  HDG 045");
    EXPECT_EQ(l.line2, "ARM DH  HND L 98");
    in.depth_m.reset();  // stale or invalid: never a number
    in.heading_deg.reset();
    EXPECT_EQ(lay_out_lcd(in).line1, "D   --   HDG ---");
    in.depth_m = 123.4;  // clamped into the columns
    EXPECT_EQ(lay_out_lcd(in).line1, "D99.99m  HDG ---");
    in.navigation_page = false;
    in.armed = false;
    EXPECT_EQ(lay_out_lcd(in).line1.substr(0, 1), "T");
    EXPECT_EQ(lay_out_lcd(in).line2, "DISARM  HND L 98");  // the hold is named while armed only
}

TEST(HandheldMapping, HoldButtonsToggleTheirAxisAndKeepTheOther) {
    EXPECT_EQ(toggled(HoldMode::Manual, true, false), HoldMode::DepthHold);
    EXPECT_EQ(toggled(HoldMode::DepthHold, true, false), HoldMode::Manual);
    EXPECT_EQ(toggled(HoldMode::HeadingHold, true, false), HoldMode::Stabilize);
    EXPECT_EQ(toggled(HoldMode::Stabilize, true, false), HoldMode::HeadingHold);
    EXPECT_EQ(toggled(HoldMode::Stabilize, false, true), HoldMode::DepthHold);
    EXPECT_EQ(toggled(HoldMode::Manual, true, true), HoldMode::Stabilize);
    HandheldMapping m(load_mapping(ConfigSection::from_string("buttons: {depth_hold: 14, heading_hold: 15}")));
    m.translate(0);
    const auto in = m.translate(1u << 14);
    EXPECT_TRUE(in.toggle_depth_hold);
    EXPECT_FALSE(in.toggle_heading_hold);
    EXPECT_FALSE(m.translate(1u << 14).toggle_depth_hold);  // held: one toggle per press
    EXPECT_TRUE(m.translate(1u << 15).toggle_heading_hold);
}

TEST(LcdLayout, SixteenColumnsOfWhatThePilotNeeds) {
    LcdInputs in;
    in.temperature_c = 21.46;
    in.humidity_pct = 45.2;
    in.battery_pct = 87.4;
    in.gain = 0.5;
    in.propulsion_heard = true;
    in.armed = true;
    in.pilot = "HND";
    in.handheld_in_control = true;
    in.link_quality_pct = 98;
    auto l = lay_out_lcd(in);
    EXPECT_EQ(l.line1, "T21 H45 B87 G0.5");
    EXPECT_EQ(l.line2, "ARMED   HND L 98");
    EXPECT_EQ(l.flags, 3);
    in.failsafe = "LINK";
    in.pilot = "---";
    in.handheld_in_control = false;
    in.battery_pct = 100;
    in.temperature_c = -0.3;
    in.humidity_pct = 5;
    in.gain = 1.0;
    in.link_quality_pct = 100;
    l = lay_out_lcd(in);
    EXPECT_EQ(l.line1, "T 0 H 5 B99 G1.0");  // right-aligned; no "-0"; a full battery fits as 99
    EXPECT_EQ(l.line2, "FS LINK --- L100");
    EXPECT_EQ(l.flags, 5);
    in.failsafe = "BAT!";
    EXPECT_EQ(lay_out_lcd(in).line2.substr(0, 8), "FS BAT! ");  // every reason fits whole
    in.leak = true;
    EXPECT_EQ(lay_out_lcd(in).line2.substr(0, 5), "LEAK!");
    // A propulsion lost while armed and restarted: said until the next arm, under a failsafe.
    in.leak = false;
    in.failsafe = "";
    in.armed = false;
    in.restarted = true;
    EXPECT_EQ(lay_out_lcd(in).line2, "RESTART --- L100");
    in.armed = true;
    EXPECT_EQ(lay_out_lcd(in).line2.substr(0, 8), "ARMED   ");
    in = {};
    l = lay_out_lcd(in);
    EXPECT_EQ(l.line1, "T-- H-- B-- G0.0");
    EXPECT_EQ(l.line2.substr(0, 7), "NO PROP");
    EXPECT_EQ(l.line1.size(), 16u);
    EXPECT_EQ(l.line2.size(), 16u);
}

TEST(LcdLayout, ANoticeTakesBothLinesWordWrappedWithItsFlag) {
    LcdInputs in;
    in.propulsion_heard = true;
    in.failsafe = "LINK";
    in.notice = "pilot input is not centred";
    auto l = lay_out_lcd(in);
    EXPECT_EQ(l.line1, "pilot input is  ");
    EXPECT_EQ(l.line2, "not centred     ");
    EXPECT_EQ(l.flags, kLcdFailsafe | kLcdNotice);  // the state bits keep their meaning
    in.notice = "thruster output failed: pca9685_at_0x40_does_not_answer and more words";
    l = lay_out_lcd(in);
    EXPECT_EQ(l.line1, "thruster output ");
    EXPECT_EQ(l.line2, "failed:         ");  // the word too long for what is left goes to no third line
    in.notice = "averyveryverylongwordindeed x";
    EXPECT_EQ(lay_out_lcd(in).line1, "averyveryverylon");
}

TEST(HandheldScript, ParsesCommandsAndNamesBadLines) {
    using K = cli::HandheldStep::Kind;
    const auto m = default_mapping();
    auto s = cli::parse_handheld_line("press forward yaw_right  # comment", m);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s[0].kind, K::Press);
    EXPECT_EQ(s[0].buttons, bit(ButtonAction::Forward) | bit(ButtonAction::YawRight));
    s = cli::parse_handheld_line("tap arm 0.5", m);
    ASSERT_EQ(s.size(), 3u);
    EXPECT_EQ(s[1].kind, K::Wait);
    EXPECT_DOUBLE_EQ(s[1].seconds, 0.5);
    EXPECT_EQ(cli::parse_handheld_line("release all", m)[0].buttons, 0xFFFF);
    EXPECT_EQ(cli::parse_handheld_line("press b15", m)[0].buttons, 1U << 15);
    EXPECT_EQ(cli::parse_handheld_line("corrupt 5", m)[0].count, 5);
    EXPECT_EQ(cli::parse_handheld_line("replay 20", m)[0].kind, K::Replay);
    EXPECT_THROW(cli::parse_handheld_line("replay 0", m), cli::ScriptError);
    EXPECT_TRUE(cli::parse_handheld_line("   # nothing", m).empty());
    EXPECT_THROW(cli::parse_handheld_line("press fowrard", m), cli::ScriptError);
    EXPECT_THROW(cli::parse_handheld_line("wait -1", m), cli::ScriptError);
    EXPECT_THROW(cli::parse_handheld_line("wait nan", m), cli::ScriptError);
    EXPECT_THROW(cli::parse_handheld_line("silent", m), cli::ScriptError);
    EXPECT_THROW(cli::parse_handheld_line("jump 3", m), cli::ScriptError);
    EXPECT_THROW(cli::parse_handheld_line("wait 1 2", m), cli::ScriptError);
}

// The I/O board's 0.5 s rule as tritonz mcu-emulator plays it.
#include "mcu_board.hpp"

namespace {
serial::Frame thrusters(std::uint16_t seq, std::uint16_t us) {
    serial::ThrustersMsg m;
    m.count = 6;
    m.pulse_us = {us, us, 1500, 1500, 1500, 1500, 0, 0};
    return serial::to_frame(m, seq);
}
}  // namespace

TEST(McuBoard, NeutralHalfASecondAfterTheLastThrustersFrameAndNotBefore) {
    cli::McuBoard board;
    EXPECT_EQ(board.reason(), cli::McuBoard::Reason::NeverHeard);
    TimePoint t{0};
    EXPECT_TRUE(board.on_frame(thrusters(1, 1700), t));
    EXPECT_EQ(board.outputs().pulse_us[0], 1700);
    // Heartbeats, servo frames and replays of the last Thrusters frame do not keep it alive.
    board.on_frame(serial::to_frame(serial::HeartbeatMsg{1, 0}, 1), t + 100ms);
    board.on_frame(serial::to_frame(serial::ServoMsg{6, 1200}, 1), t + 200ms);
    EXPECT_FALSE(board.on_frame(thrusters(1, 1700), t + 300ms));
    EXPECT_EQ(board.old_frames(), 1u);
    EXPECT_FALSE(board.tick(t + 499ms));
    EXPECT_EQ(board.outputs().pulse_us[0], 1700);
    EXPECT_TRUE(board.tick(t + 500ms));
    EXPECT_EQ(board.reason(), cli::McuBoard::Reason::Silence);
    EXPECT_EQ(board.outputs().pulse_us[0], 1500);
    EXPECT_EQ(board.outputs().pulse_us[1], 1500);
    EXPECT_EQ(board.servo_us(), 1200);  // the grip stays
    // A restarted propulsion counts from 1 again, and is followed.
    EXPECT_TRUE(board.on_frame(thrusters(1, 1600), t + 2s));
    EXPECT_EQ(board.reason(), cli::McuBoard::Reason::Following);
    EXPECT_EQ(board.outputs().pulse_us[0], 1600);
}

TEST(McuBoard, ClampsPulsesToTheEscRange) {
    cli::McuBoard board;
    board.on_frame(thrusters(1, 2500), TimePoint{0});
    EXPECT_EQ(board.outputs().pulse_us[0], 2000);
    board.on_frame(thrusters(2, 10), TimePoint{0});
    EXPECT_EQ(board.outputs().pulse_us[0], 1000);
}
