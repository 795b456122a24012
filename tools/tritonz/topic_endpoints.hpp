#pragma once
// How `topic list` and `topic info` print what discovery saw of one topic.

#include <ostream>
#include <string>

#include "tritonz/runtime/discovery.hpp"

namespace tritonz::cli {

// "NAME  TYPE  writers: N  readers: M", then one line per distinct QoS with its count.
void print_topic(std::ostream& out, const std::string& name, const TopicEndpoints& seen, bool verbose);

// Only the endpoints in vehicle `vehicle`'s partition (tritonz/<vehicle>).
TopicEndpoints of_vehicle(const TopicEndpoints& seen, const std::string& vehicle);

}  // namespace tritonz::cli
