// The video service's logic without DDS: the synthetic scene, the detector on it, the quality
// ladder and its adaptation on a fake clock, receiver counting, and capture sources that fail.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <numbers>

#include "tritonz/common/config.hpp"
#include "tritonz/video/byte_budget.hpp"
#include "tritonz/video/frame_source.hpp"
#include "tritonz/video/object_detector.hpp"
#include "tritonz/video/quality_adapter.hpp"
#include "tritonz/video/receiver_stats.hpp"
#include "tritonz/video/synthetic_scene.hpp"

namespace tritonz::video {
namespace {

using namespace std::chrono_literals;

DetectorConfig shipped_detector() {
    const auto config = ConfigSection::load_file(std::string(TRITONZ_DEPLOY_DIR) + "/config/video.yaml");
    return load_detector_config(config.section("detection"));
}

// The share of `b` that `a` covers, both in pixels.
double overlap(const cv::Rect& a, const cv::Rect& b) { return static_cast<double>((a & b).area()) / std::max(1, b.area()); }

cv::Rect to_pixels(const Found& f, const cv::Mat& img) {
    const auto w = static_cast<float>(img.cols), h = static_cast<float>(img.rows);
    return {static_cast<int>(f.x * w), static_cast<int>(f.y * h), static_cast<int>(f.width * w), static_cast<int>(f.height * h)};
}

TEST(SyntheticScene, SameSeedAndFrameGiveTheSamePixels) {
    SyntheticScene a(640, 480, 7), b(640, 480, 7), c(640, 480, 8);
    const cv::Mat fa = a.render(12, 1000000000, 0.1);
    const cv::Mat fb = b.render(12, 1000000000, 0.1);
    EXPECT_EQ(cv::norm(fa, fb, cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(fa, c.render(12, 1000000000, 0.1), cv::NORM_L1), 0.0) << "another seed, another scene";
    EXPECT_GT(cv::norm(fa, a.render(13, 1033000000, 0.1), cv::NORM_L1), 0.0) << "particles drift, the stamp changes";
    EXPECT_EQ(fa.cols, 640);
    EXPECT_EQ(fa.rows, 480);
    EXPECT_EQ(fa.type(), CV_8UC3);
}

TEST(SyntheticScene, PansWithTheHeading) {
    SyntheticScene s(640, 480, 1);
    s.render(0, 0, 0.0);
    const auto at0 = s.drawn();
    s.render(0, 0, 0.2);  // turned 0.2 rad to starboard: what was ahead moves left
    const auto turned = s.drawn();
    bool compared = false;
    for (const auto& a : at0) {
        for (const auto& b : turned) {
            if (a.label == b.label) {
                const double expected = 0.2 / SyntheticScene::kFieldOfViewRad * 640;
                EXPECT_NEAR(a.box.x - b.box.x, expected, 2.0) << a.label;
                compared = true;
            }
        }
    }
    EXPECT_TRUE(compared);
    s.render(0, 0, std::numbers::pi);  // facing away: nothing of the scene in view
    EXPECT_TRUE(s.drawn().empty());
}

TEST(ObjectDetector, FindsTheMarkersAndBuoysTheSceneDrew) {
    SyntheticScene scene(640, 480, 3);
    const ObjectDetector detector(shipped_detector());
    for (const double heading : {0.0, 0.05, -0.1}) {
        const cv::Mat img = scene.render(5, 0, heading);
        ASSERT_GE(scene.drawn().size(), 3u) << "heading " << heading;
        // Through JPEG, as the frames travel.
        std::vector<std::uint8_t> jpeg;
        cv::imencode(".jpg", img, jpeg, {cv::IMWRITE_JPEG_QUALITY, 80});
        const auto found = detector.detect(cv::imdecode(jpeg, cv::IMREAD_COLOR));
        for (const auto& drawn : scene.drawn()) {
            const auto hit = std::find_if(found.begin(), found.end(), [&](const Found& f) {
                return f.label == drawn.label && overlap(to_pixels(f, img), drawn.box) > 0.8 &&
                       overlap(drawn.box, to_pixels(f, img)) > 0.8;
            });
            EXPECT_NE(hit, found.end()) << drawn.label << " at heading " << heading << " not found where drawn";
        }
        EXPECT_EQ(found.size(), scene.drawn().size()) << "nothing found that was not drawn (particles are no buoys)";
    }
}

TEST(ObjectDetector, BrokenBlobConfigNamesTheKey) {
    const auto config = ConfigSection::from_string("blobs:\n  - label: red\n    hsv_low: [200, 0, 0]\n    hsv_high: [10, 255, 255]\n");
    try {
        load_detector_config(config);
        FAIL() << "a hue over 179 was accepted";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("hsv_low"), std::string::npos) << e.what();
    }
}

TEST(QualityLadder, QualityFirstThenResolutionThenRate) {
    const auto l = make_ladder({640, 480, 30, 80}, 50);
    ASSERT_EQ(l.size(), 4u);
    EXPECT_EQ(l[1].jpeg_quality, 50);
    EXPECT_EQ(l[1].width, 640);
    EXPECT_EQ(l[2].width, 320);
    EXPECT_EQ(l[2].height, 240);
    EXPECT_DOUBLE_EQ(l[2].fps, 30);
    EXPECT_DOUBLE_EQ(l[3].fps, 15);
}

TEST(QualityAdapter, StepsDownOnLossesAndBackUpWhenFramesFlow) {
    QualityAdapter a(make_ladder({640, 480, 30, 80}, 50), AdaptationParams{});
    TimePoint t{0};
    const auto report = [&](std::uint32_t received, std::uint32_t lost) {
        t += 1s;
        return a.on_report({"web", received, lost, 0}, t);
    };
    EXPECT_FALSE(report(30, 0));
    EXPECT_TRUE(report(24, 6));  // 20 % lost
    EXPECT_EQ(a.level(), 1);
    EXPECT_NE(a.reason().find("web"), std::string::npos);
    EXPECT_FALSE(report(24, 6)) << "held: the last step's effect is not known yet";
    EXPECT_TRUE(report(24, 6));
    EXPECT_EQ(a.level(), 2);
    for (int i = 0; i < 5; ++i) {
        EXPECT_FALSE(report(30, 0)) << "recovering, second " << i;
    }
    EXPECT_TRUE(report(30, 0));  // 5 s after the first clean report
    EXPECT_EQ(a.level(), 1);
    for (int i = 0; i < 4; ++i) {
        EXPECT_FALSE(report(30, 0)) << "each step up waits its own 5 s";
    }
    EXPECT_TRUE(report(30, 0));
    EXPECT_EQ(a.level(), 0);
    EXPECT_EQ(a.reason(), "configured setting");
}

TEST(QualityAdapter, LateFramesCountAndEveryReceiverMustBeWellToStepUp) {
    QualityAdapter a(make_ladder({640, 480, 30, 80}, 50), AdaptationParams{});
    TimePoint t{1s};
    EXPECT_TRUE(a.on_report({"web", 30, 0, 5}, t));  // all arrived, 5 of 30 late
    for (int i = 0; i < 10; ++i) {
        t += 1s;
        a.on_report({"web", 30, 0, 0}, t);
        a.on_report({"recorder", 38, 2, 0}, t);  // 5 % lost: not enough to step down, too much to step up
    }
    EXPECT_EQ(a.level(), 1) << "one receiver still losing frames holds the level";
    // The recorder goes away: its reports age out and the web's clean ones bring the level up.
    for (int i = 0; i < 12; ++i) {
        t += 1s;
        a.on_report({"web", 30, 0, 0}, t);
    }
    EXPECT_EQ(a.level(), 0);
}

TEST(ReceiverStats, CountsGapsLateFramesAndRestarts) {
    ReceiverStats s;
    const std::uint64_t ms = 1000000;
    s.on_frame(1, 0, 10 * ms, TimePoint{0ms});
    s.on_frame(2, 0, 20 * ms, TimePoint{10ms});
    s.on_frame(5, 0, 300 * ms, TimePoint{300ms});  // 3 and 4 lost; 290 ms slower than the fastest: late
    s.on_frame(5, 0, 300 * ms, TimePoint{300ms});  // duplicate
    auto w = s.take();
    EXPECT_EQ(w.received, 3u);
    EXPECT_EQ(w.lost, 2u);
    EXPECT_EQ(w.late, 1u);
    EXPECT_NEAR(*w.latency_p50_ms, 20.0, 1e-9);
    s.on_frame(1, 0, 5 * ms, TimePoint{400ms});  // the writer restarted
    w = s.take();
    EXPECT_EQ(w.received, 1u);
    EXPECT_EQ(w.lost, 0u);
    EXPECT_FALSE(s.take().latency_p50_ms);
}

TEST(ReceiverStats, ACameraClockAnHourOffMakesNoFrameLate) {
    const std::int64_t hour = 3600LL * 1000000000LL, ms = 1000000;
    for (const std::int64_t offset : {hour, -hour}) {
        ReceiverStats s;
        const std::int64_t here = 1'700'000'000LL * 1000000000LL;
        for (int i = 0; i < 30; ++i) {
            const std::int64_t captured = here + i * 33 * ms;  // the camera host stamps with its clock
            s.on_frame(static_cast<std::uint32_t>(i + 1), static_cast<std::uint64_t>(captured + offset),
                       static_cast<std::uint64_t>(captured + (5 + i % 3) * ms), TimePoint{std::chrono::milliseconds(i * 33)});
        }
        s.on_frame(31, static_cast<std::uint64_t>(here + 31 * 33 * ms + offset),
                   static_cast<std::uint64_t>(here + 31 * 33 * ms + 400 * ms), TimePoint{std::chrono::milliseconds(31 * 33 + 400)});
        const auto w = s.take();
        EXPECT_EQ(w.received, 31u);
        EXPECT_EQ(w.late, 1u) << "only the frame 400 ms slower than the others";
    }
}

TEST(FrameSource, MissingDeviceSaysSoAndCanBeRetried) {
    SourceConfig c;
    c.backend = "v4l2";
    c.device = "/dev/video-not-here";
    auto src = make_frame_source(c);
    const auto why = src->open();
    ASSERT_TRUE(why);
    EXPECT_NE(why->find("/dev/video-not-here does not exist"), std::string::npos) << *why;
    EXPECT_FALSE(src->is_open());
    EXPECT_TRUE(src->open()) << "a retry asks again and says why again";
}

TEST(FrameSource, NotAVideoDevice) {
    SourceConfig c;
    c.backend = "v4l2";
    c.device = "/dev/null";
    auto src = make_frame_source(c);
    const auto why = src->open();
    ASSERT_TRUE(why);
    EXPECT_NE(why->find("not a V4L2 capture device"), std::string::npos) << *why;
}

TEST(FrameSource, FilePlaysInALoop) {
    const auto path = std::filesystem::temp_directory_path() / "tritonz_video_test.avi";
    {
        cv::VideoWriter w(path.string(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, {160, 120});
        ASSERT_TRUE(w.isOpened());
        for (int i = 0; i < 3; ++i) {
            w.write(cv::Mat(120, 160, CV_8UC3, cv::Scalar(i * 80, 0, 0)));
        }
    }
    SourceConfig c;
    c.backend = "file";
    c.file = path.string();
    auto src = make_frame_source(c);
    ASSERT_FALSE(src->open());
    cv::Mat f;
    std::string why;
    std::vector<double> blues;
    for (int i = 0; i < 7; ++i) {
        ASSERT_TRUE(src->read(f, why)) << "frame " << i << ": " << why;
        blues.push_back(cv::mean(f)[0]);
    }
    EXPECT_NEAR(blues[3], blues[0], 3.0) << "after the last frame comes the first";
    EXPECT_GT(blues[2], blues[1]);
    std::filesystem::remove(path);
}

}  // namespace
}  // namespace tritonz::video

namespace tritonz::video {
namespace {

TEST(ByteBudget, AdmitsFramesAtTheBudgetOnAverage) {
    using namespace std::chrono_literals;
    ByteBudget b(300000);  // 300 kB/s, 60 kB burst
    TimePoint t{0};
    int admitted = 0;
    for (int i = 0; i < 300; ++i) {  // 10 s at 30 fps of 20 kB frames: 600 kB/s offered
        admitted += b.admit(20000, t) ? 1 : 0;
        t += 33333333ns;
    }
    EXPECT_NEAR(admitted * 20000.0 / 10.0, 300000.0, 25000.0);
    ByteBudget none(0);
    EXPECT_TRUE(none.admit(1u << 20, TimePoint{0}));
}

TEST(ByteBudget, AFrameLargerThanTheBurstStillGoesThenWaitsItsTime) {
    using namespace std::chrono_literals;
    ByteBudget b(100000);  // 20 kB burst
    EXPECT_TRUE(b.admit(50000, TimePoint{0}));
    EXPECT_FALSE(b.admit(50000, TimePoint{200ms}));
    EXPECT_FALSE(b.admit(50000, TimePoint{450ms}));
    EXPECT_TRUE(b.admit(50000, TimePoint{510ms})) << "50 kB at 100 kB/s: the next frame 0.5 s after it";
}

}  // namespace
}  // namespace tritonz::video
