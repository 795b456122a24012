#include "trial_support.hpp"

#include <ctime>
#include <iostream>

namespace tritonz::cli {

std::string trial_file_stamp() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    localtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof(buf), "%Y%m%d-%H%M%S", &tm);
    return buf;
}

bool wait_for_vehicle(Context& ctx, const std::function<bool()>& found) {
    for (int i = 0; i < 100 && !found() && !ctx.shutdown->requested(); ++i) {
        ctx.shutdown->wait_for(std::chrono::milliseconds(50));
    }
    return found();
}

bool set_up_water(Writer<msg::SimControl>& control, bool waves) {
    if (control.matched_readers() == 0) {
        if (waves) {
            std::cout << "no simulator in the data space: make the waves in the pool yourself\n";
        }
        return false;
    }
    msg::SimControl c;
    c.reset(true);
    c.scenario(waves ? "waves" : "still");
    control.publish(c);
    control.wait_acknowledged(std::chrono::seconds(1));
    return true;
}

void set_scenario(Writer<msg::SimControl>& control, const std::string& scenario) {
    msg::SimControl c;
    c.scenario(scenario);
    control.publish(c);
    control.wait_acknowledged(std::chrono::seconds(1));
}

}  // namespace tritonz::cli
