#pragma once
// What `tritonz keys` makes (the layout is in tritonz/runtime/security.hpp): a CA, an identity per
// node, and the signed governance and permissions that say who may write what. Plain OpenSSL, no
// DDS: unit-testable alone.

#include <ctime>
#include <string>
#include <vector>

namespace tritonz::cli {

struct KeysRequest {
    std::string out_dir;
    std::vector<std::string> nodes{"vehicle", "topside", "gateway", "web"};
    std::time_t not_before = 0;  // 0: an hour before now (a topside clock a little behind still works)
    int days = 365 * 5;
};

// Who may publish each topic, from the topic list's writers (topics.hpp): vehicle topics only by
// "vehicle", pilot topics only by "topside", "web" and "gateway", which also writes its own
// gateway/link and health. Every node may subscribe to everything.
std::vector<std::string> publishable_topics(const std::string& node);

// Writes the directory. Throws std::runtime_error naming what failed (an existing CA is never
// overwritten: its signatures are what every host trusts).
void make_keys(const KeysRequest& request);

// The XML documents, before signing (for tests and for reading).
std::string governance_xml();
std::string permissions_xml(const std::string& node, std::time_t not_before, std::time_t not_after);

}  // namespace tritonz::cli
