#pragma once
// Helpers shared by the test suites.
#include <unistd.h>

#include <functional>
#include <string>

namespace tritonz::testing {

// The message of the exception `f` throws, or "<no error>": tests compare whole error sentences.
template <class Error>
std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "<no error>";
}

// A vehicle name (DDS partition) of this process alone, so test runs on one machine never mix.
inline std::string unique_vehicle(const std::string& stem) { return stem + std::to_string(getpid()); }

}  // namespace tritonz::testing
