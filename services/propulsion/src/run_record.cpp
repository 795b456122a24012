#include "tritonz/propulsion/run_record.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <ctime>
#include <fstream>
#include <sstream>

namespace tritonz::propulsion {

namespace {
constexpr std::int64_t kAliveEveryNs = 1'000'000'000;  // "lost at" is good to a second

std::string local_hms(std::int64_t realtime_ns) {
    const std::time_t t = static_cast<std::time_t>(realtime_ns / 1'000'000'000);
    std::tm tm{};
    localtime_r(&t, &tm);
    return fmt::format("{:%H:%M:%S}", tm);
}
}  // namespace

bool propulsion_running(pid_t pid) {
    // comm is cut at 15 characters: "tritonz-propuls".
    std::ifstream comm("/proc/" + std::to_string(pid) + "/comm");
    std::string name;
    return std::getline(comm, name) && name.rfind("tritonz-propuls", 0) == 0;
}

RunRecord::RunRecord(std::filesystem::path file, pid_t self, std::function<bool(pid_t)> running)
    : file_(std::move(file)), self_(self) {
    std::ifstream in(file_);
    if (!in) {
        return;  // the first propulsion since boot, or the directory is new
    }
    long pid = 0;
    int armed = 0;
    std::int64_t alive_ns = 0;
    std::string carried;
    for (std::string line; std::getline(in, line);) {
        std::istringstream fields(line);
        std::string key;
        fields >> key;
        if (key == "pid") {
            fields >> pid;
        } else if (key == "armed") {
            fields >> armed;
        } else if (key == "alive_ns") {
            fields >> alive_ns;
        } else if (key == "event") {
            std::getline(fields >> std::ws, carried);
        }
    }
    if (pid > 0 && pid != self_ && running(static_cast<pid_t>(pid))) {
        owned_ = false;  // it still runs: this one is the duplicate, and its record is not ours
        return;
    }
    if (armed == 1 && pid > 0) {
        event_ = fmt::format("previous process (pid {}) lost at {} while armed", pid, local_hms(alive_ns));
    } else if (!carried.empty()) {
        event_ = carried;
    }
}

RunRecord::~RunRecord() {
    if (!writer_.joinable()) {
        return;
    }
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    changed_.notify_all();
    writer_.join();
}

void RunRecord::update(bool armed, const std::string& carried, std::int64_t now_ns) {
    if (!owned_) {
        return;
    }
    const bool changed = !written_once_ || armed != written_armed_ || carried != written_carried_;
    if (!changed && !(armed && now_ns - written_ns_ >= kAliveEveryNs)) {
        return;
    }
    const bool worth_saying = !written_once_ || armed != written_armed_;
    written_once_ = true;
    written_armed_ = armed;
    written_carried_ = carried;
    written_ns_ = now_ns;
    std::string text = fmt::format("pid {}\narmed {}\nalive_ns {}\n", self_, armed ? 1 : 0, now_ns);
    if (!carried.empty()) {
        text += "event " + carried + "\n";
    }
    {
        std::lock_guard lock(mutex_);
        const bool say = worth_saying || (pending_ && pending_->worth_saying);
        pending_ = Content{std::move(text), say};
        if (!writer_.joinable()) {
            writer_ = std::thread([this] { write_loop(); });
        }
    }
    changed_.notify_all();
}

void RunRecord::flush() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return !pending_ && !writing_; });
}

void RunRecord::write_loop() {
    std::unique_lock lock(mutex_);
    for (;;) {
        changed_.wait(lock, [this] { return pending_ || stopping_; });
        if (!pending_) {
            return;  // stopping, and nothing left to write
        }
        const Content content = std::move(*pending_);
        pending_.reset();
        writing_ = true;
        lock.unlock();
        write(content);
        lock.lock();
        writing_ = false;
        changed_.notify_all();
    }
}

void RunRecord::write(const Content& content) const {
    // Whole or not at all: a process killed mid-write leaves the previous record.
    const auto tmp = std::filesystem::path(file_.string() + ".new");
    {
        std::ofstream out(tmp, std::ios::trunc);
        out << content.text;
        if (!out) {
            if (content.worth_saying) {
                spdlog::warn("cannot write {}: a successor will not know whether this process was armed", tmp.string());
            }
            return;
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, file_, ec);
    if (ec && content.worth_saying) {
        spdlog::warn("cannot write {}: {}", file_.string(), ec.message());
    }
}

std::filesystem::path run_record_path(const std::string& vehicle) {
    const char* dir = std::getenv("RUNTIME_DIRECTORY");
    if (dir == nullptr || *dir == '\0') {
        dir = std::getenv("XDG_RUNTIME_DIR");
    }
    if (dir == nullptr || *dir == '\0') {
        dir = "/tmp";
    }
    return std::filesystem::path(dir) / ("tritonz-propulsion-" + (vehicle.empty() ? std::string("default") : vehicle) + ".run");
}

}  // namespace tritonz::propulsion
