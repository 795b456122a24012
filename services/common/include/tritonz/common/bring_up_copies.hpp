#pragma once
// Which datagrams to send more than once while a participant comes up over a lossy link.
//
// A fresh participant with DDS Security on must finish a handshake (three messages, a lost one
// resent after 1 s), a crypto token exchange (a lost token repaired by a 3 s heartbeat) and
// secure discovery before its first request can match; Fast DDS 2.9.1 lets none of those timers
// be set. At 20 % loss a message is lost one time in five; sent three times, one in 125. Copies
// cost nothing at the receiver: every reader drops a sequence number it already has, and 2.9.1
// keeps no replay state (docs/ or README, "The tether").
//
// Two bring-ups are covered: this participant's own (every small datagram it sends in its first
// window), and a remote one's, from its first SPDP announcement on (datagrams to the unicast
// locators it announced). Each is capped by a byte budget, so whatever starts flowing once they
// match (video to a new viewer) is not multiplied for long.

#include <array>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "tritonz/common/clock.hpp"

namespace tritonz {

struct Udp4Endpoint {
    std::array<std::uint8_t, 4> address{};
    std::uint32_t port = 0;
    auto operator<=>(const Udp4Endpoint&) const = default;
};

struct BringUpParams {
    int copies = 1;                        // 1: off
    std::size_t max_datagram = 16 * 1024;  // larger datagrams (video) are sent once
    Duration window = std::chrono::seconds(10);
    std::size_t budget_bytes = 256 * 1024;  // of extra copies, per bring-up
};

class BringUpCopies {
public:
    // At most this many remote bring-ups are followed; the oldest makes room.
    static constexpr std::size_t kMaxPeers = 256;

    BringUpCopies(BringUpParams params, TimePoint created);

    // An SPDP announcement of participant `prefix` with its unicast locators. Its first one
    // starts its window; later ones add locators to it but do not extend it.
    void on_announcement(const std::array<std::uint8_t, 12>& prefix, const std::vector<Udp4Endpoint>& unicast,
                         TimePoint now);

    // How many times to send a datagram of `size` bytes to `destinations` now (1: once); the
    // extra bytes are counted against the budgets that asked for them.
    int copies_for(std::size_t size, const std::vector<Udp4Endpoint>& destinations, TimePoint now);

    const BringUpParams& params() const { return params_; }

private:
    struct Budget {
        TimePoint until{0};
        std::size_t left = 0;
        bool wants(std::size_t extra, TimePoint now) const { return now < until && left >= extra; }
    };
    struct Peer {
        TimePoint first_seen{0};
        Budget budget;
        std::vector<Udp4Endpoint> unicast;
    };
    void forget_oldest();

    BringUpParams params_;
    Budget own_;
    std::map<std::array<std::uint8_t, 12>, Peer> peers_;
    std::map<Udp4Endpoint, std::array<std::uint8_t, 12>> by_endpoint_;  // the newest announcer of each
};

}  // namespace tritonz
