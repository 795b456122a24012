#include "bench_support.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace tritonz::bench {

pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
    std::vector<char*> argv;
    for (const auto& a : args) {
        argv.push_back(const_cast<char*>(a.c_str()));
    }
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
        throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(rc));
    }
    return pid;
}

void stop(pid_t pid) {
    kill(pid, SIGINT);
    // A process that gets no CPU (tritonz-video at cpu_policy idle on a busy machine) would keep
    // the bench waiting: 10 s to stop on request, then it is killed.
    for (int i = 0; i < 1000; ++i) {
        if (waitpid(pid, nullptr, WNOHANG) == pid) {
            return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
}

Stats summarise(std::vector<double> v, std::size_t lost) {
    Stats s;
    s.lost = lost;
    std::sort(v.begin(), v.end());
    s.n = v.size();
    if (!v.empty()) {
        s.p50 = v[v.size() / 2];
        s.p99 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(v.size())))];
        s.max = v.back();
    }
    return s;
}

DdsOptions bench_options(const std::string& vehicle, Path path) {
    DdsOptions o = DdsOptions::from_environment();
    o.vehicle = vehicle;
    o.participant_name = "tritonz-bench";
    o.shared_memory = !path.udp_only;
    o.rtps_guard = path.guard;
    return o;
}

KeepAlive::KeepAlive(RoundTrip& rt)
    : thread_([this, &rt] {
          while (!done_) {
              rt.publish(0.0);
              std::this_thread::sleep_for(std::chrono::milliseconds(20));
          }
      }) {}

KeepAlive::~KeepAlive() {
    done_ = true;
    thread_.join();
}

RequestResult arm_through(Participant& p, RoundTrip& through) {
    PilotClient arming(p, msg::PILOT_SOURCE_TEST, "tritonz-bench");
    for (int i = 0; i < 10; ++i) {
        through.once(0.0);
    }
    KeepAlive alive(through);
    return arming.arm(std::chrono::seconds(5));
}

// CPU seconds (user + system) a process has used, from /proc/PID/stat.
double cpu_seconds(pid_t pid) {
    std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
    std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const auto close = text.rfind(')');
    if (close == std::string::npos) {
        return 0;
    }
    std::istringstream rest(text.substr(close + 2));
    std::string field;
    double utime = 0, stime = 0;
    for (int i = 3; rest >> field; ++i) {  // fields 14 and 15, counting from 1
        if (i == 14) {
            utime = std::stod(field);
        } else if (i == 15) {
            stime = std::stod(field);
            break;
        }
    }
    return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// The share of CPU time no process wanted over `window`, from /proc/stat's first line (idle and
// iowait over all fields).
double idle_share(Duration window) {
    const auto read = [] {
        std::ifstream f("/proc/stat");
        std::string cpu;
        f >> cpu;
        std::vector<double> v;
        for (double x; v.size() < 8 && f >> x;) {
            v.push_back(x);
        }
        double total = 0;
        for (const double x : v) {
            total += x;
        }
        return std::pair{v.size() > 4 ? v[3] + v[4] : 0.0, total};
    };
    const auto [idle0, total0] = read();
    std::this_thread::sleep_for(window);
    const auto [idle1, total1] = read();
    return total1 > total0 ? (idle1 - idle0) / (total1 - total0) : 1.0;
}

// One round trip at a time, 2 ms apart, alternating two tiny surges (each one a change).
Stats measure_commands(RoundTrip& through, int samples) {
    std::vector<double> v;
    std::size_t lost = 0;
    for (int i = 0; i < samples; ++i) {
        const auto l = through.once(i % 2 ? 0.02 : 0.0);
        l ? v.push_back(*l) : void(++lost);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return summarise(v, lost);
}

}  // namespace tritonz::bench
