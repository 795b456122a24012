#include "bench_support.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstring>
#include <atomic>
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

}  // namespace tritonz::bench
