// What a propulsion process leaves for its successor (kill -9 while armed: the new process says
// the previous one was lost, and when), in a temporary directory with a fake process table.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <set>

#include "tritonz/propulsion/run_record.hpp"

namespace tritonz::propulsion {
namespace {

class RunRecordTest : public ::testing::Test {
protected:
    RunRecordTest() {
        char pattern[] = "/tmp/run_record_test.XXXXXX";
        dir_ = mkdtemp(pattern);
        file_ = dir_ / "tritonz-propulsion-v.run";
        setenv("TZ", "UTC", 1);
        tzset();
    }
    ~RunRecordTest() override { std::filesystem::remove_all(dir_); }
    RunRecord open(pid_t self) {
        return RunRecord(file_, self, [this](pid_t pid) { return running_.count(pid) > 0; });
    }
    // 2026-12-19 09:12:03.5 UTC
    static constexpr std::int64_t kAt = 1797671523'500'000'000;
    std::filesystem::path dir_, file_;
    std::set<pid_t> running_;
};

TEST_F(RunRecordTest, AFirstProcessHasNoPredecessor) {
    auto r = open(100);
    EXPECT_FALSE(r.predecessor_event().has_value());
    r.update(false, "", kAt);
    r.flush();
    EXPECT_TRUE(std::filesystem::exists(file_));
}

// The control loop reports its state each cycle: a file system that hangs (here the temporary
// file is a FIFO with no reader, so opening it for the write blocks) must not hold it up.
TEST_F(RunRecordTest, UpdateReturnsWhileTheFileSystemHangs) {
    const auto tmp = std::filesystem::path(file_.string() + ".new");
    ASSERT_EQ(mkfifo(tmp.c_str(), 0600), 0);
    auto r = open(100);
    r.update(true, "", kAt);  // returns, though no write can complete until a reader comes
    std::ifstream fifo(tmp);  // the reader: the write goes through
    const std::string first((std::istreambuf_iterator<char>(fifo)), std::istreambuf_iterator<char>());
    EXPECT_EQ(first, "pid 100\narmed 1\nalive_ns " + std::to_string(kAt) + "\n");
    r.update(false, "", kAt + 1);  // a plain file this time, renamed over the FIFO
    r.flush();
    std::ifstream record(file_);
    const std::string last((std::istreambuf_iterator<char>(record)), std::istreambuf_iterator<char>());
    EXPECT_EQ(last, "pid 100\narmed 0\nalive_ns " + std::to_string(kAt + 1) + "\n");
}

TEST_F(RunRecordTest, LostWhileArmedIsToldBySuccessorWithTheLastSecondAlive) {
    {
        auto r = open(100);
        r.update(false, "", kAt - 5'000'000'000);
        r.update(true, "", kAt - 2'000'000'000);
        r.update(true, "", kAt - 1'500'000'000);  // within the second: not written
        r.update(true, "", kAt);                  // a second on: alive at 09:12:03
    }  // killed: no clean update
    const auto next = open(101);
    EXPECT_EQ(next.predecessor_event().value_or(""), "previous process (pid 100) lost at 09:12:03 while armed");
    EXPECT_LE(next.predecessor_event()->size(), 64u);  // SafetyEvent.detail's bound
}

TEST_F(RunRecordTest, ADisarmedOrCleanlyStoppedPredecessorIsNoEvent) {
    {
        auto r = open(100);
        r.update(true, "", kAt);
        r.update(false, "", kAt + 1);  // disarmed, as the shutdown path does
    }
    EXPECT_FALSE(open(101).predecessor_event().has_value());
}

TEST_F(RunRecordTest, TheEventIsCarriedUntilAnArmClearsIt) {
    {
        auto r = open(100);
        r.update(true, "", kAt);
    }
    std::string event;
    {
        auto second = open(101);
        event = second.predecessor_event().value();
        second.update(false, event, kAt + 1'000'000'000);  // restarted, not armed again, lost again
    }
    {
        auto third = open(102);
        EXPECT_EQ(third.predecessor_event().value_or(""), event);
        third.update(true, "", kAt + 5'000'000'000);  // the pilot armed: cleared
        third.update(false, "", kAt + 6'000'000'000);
    }
    EXPECT_FALSE(open(103).predecessor_event().has_value());
}

TEST_F(RunRecordTest, ASecondProcessBesideARunningOneLeavesItsRecordAlone) {
    auto first = open(100);
    first.update(true, "", kAt);
    first.flush();
    running_.insert(100);
    auto second = open(200);
    EXPECT_FALSE(second.owned());
    EXPECT_FALSE(second.predecessor_event().has_value());  // the first is not lost: it runs
    second.update(false, "", kAt + 1);
    running_.clear();
    EXPECT_EQ(open(300).predecessor_event().value_or(""), "previous process (pid 100) lost at 09:12:03 while armed");
}

TEST_F(RunRecordTest, AnUnwritableDirectoryCostsOnlyTheRecord) {
    auto r = RunRecord(dir_ / "missing" / "x.run", 100, [](pid_t) { return false; });
    EXPECT_FALSE(r.predecessor_event().has_value());
    r.update(true, "", kAt);  // a warning, no throw
    r.flush();
    EXPECT_FALSE(std::filesystem::exists(dir_ / "missing"));
}

TEST_F(RunRecordTest, APidReusedByAnotherProgramIsNotAPropulsion) {
    EXPECT_FALSE(propulsion_running(getpid()));  // this test's own pid is no tritonz-propulsion
}

}  // namespace
}  // namespace tritonz::propulsion
