#pragma once
// What a propulsion process leaves for the next one on the same vehicle: its pid, whether it is
// armed, when it was last alive while armed, and a restart event no arm has cleared yet. A
// process killed outright (kill -9, a watchdog abort) cannot say that it was lost while armed;
// its successor reads this record and says it for it, until the pilot arms again.
// The file lives where a restart keeps it and a reboot clears it (systemd's RuntimeDirectory).
// It is written on a thread of its own: the control loop that reports its state never waits for
// the file system (a rename on ext4 behind a busy journal stood the loop still for 0.6 s, which
// the loop's own stall check rightly took for a frozen process, and disarmed).

#include <sys/types.h>

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace tritonz::propulsion {

// Whether `pid` is a running propulsion process (not merely a reused pid).
bool propulsion_running(pid_t pid);

class RunRecord {
public:
    // Reads what the previous process left. While that process still runs (a second propulsion
    // started beside it, which will stop), this one leaves the record alone: it never writes.
    RunRecord(std::filesystem::path file, pid_t self, std::function<bool(pid_t)> running = propulsion_running);
    // Writes what update asked for last, then stops the writing thread.
    ~RunRecord();
    RunRecord(const RunRecord&) = delete;
    RunRecord& operator=(const RunRecord&) = delete;

    // "previous process (pid 1200) lost at 09:12:03 while armed" (local time; it fits the
    // status's 64-character event), or the event the previous process itself still carried.
    std::optional<std::string> predecessor_event() const { return event_; }

    // This process's state, at every arm or disarm and at least once a second while armed
    // (`now_ns`: CLOCK_REALTIME). `carried`: a restart event not yet cleared by an arm.
    // Returns without waiting for the write; a write still pending is replaced by the newer state.
    void update(bool armed, const std::string& carried, std::int64_t now_ns);

    // Waits until what update asked for is written (or has failed).
    void flush();

    bool owned() const { return owned_; }

private:
    struct Content {
        std::string text;
        bool worth_saying;  // a failure is logged once per state, not each second
    };
    void write_loop();
    void write(const Content& content) const;

    std::filesystem::path file_;
    pid_t self_;
    bool owned_ = true;
    std::optional<std::string> event_;
    bool written_armed_ = false;
    std::string written_carried_;
    std::int64_t written_ns_ = 0;
    bool written_once_ = false;

    std::mutex mutex_;
    std::condition_variable changed_;
    std::optional<Content> pending_;
    bool writing_ = false;
    bool stopping_ = false;
    std::thread writer_;  // started by the first update: a record never written needs none
};

// The record's place: $RUNTIME_DIRECTORY (systemd), else $XDG_RUNTIME_DIR, else /tmp; one file
// per vehicle name, so simulated vehicles side by side keep theirs apart.
std::filesystem::path run_record_path(const std::string& vehicle);

}  // namespace tritonz::propulsion
