#pragma once
// Which datagrams to send more than once while a participant comes up over a lossy link.
//
// A fresh participant with DDS Security on must finish a handshake (three messages, a lost one
// resent after 1 s), a crypto token exchange (a lost token repaired by a 3 s heartbeat) and
// secure discovery before its first request can match; Fast DDS 2.9.1 lets none of those timers
// be set. At 20 % loss a message is lost one time in five; sent three times, one in 125. Copies
// cost nothing at the receiver: every reader drops a sequence number it already has, and 2.9.1
// keeps no replay state (docs/tether.md).
//
// Two bring-ups are covered: this participant's own (every small datagram it sends in its first
// window), and a remote one's, from its first SPDP announcement on (datagrams to the unicast
// locators it announced). Each is capped by a byte budget, so whatever starts flowing once they
// match (video to a new viewer) is not multiplied for long.
//
// What it learns from announcements also says which participant listens where: Fast DDS sends
// each handshake message, addressed to one participant, to every participant it knows, and the
// others drop it; `reaching` picks the addressee's locators.
//
// A participant that announces several addresses gets every datagram at each of them already
// (Fast DDS sends to all): its copies go to one, the address its announcements came from, so a
// bring-up does not fill the link's queue with copies of copies (with two addresses each at 20 %
// loss, the queue of a 10 Mbit/s tether dropped 9 % of topside's packets, 0.8 % with one).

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

    // An SPDP announcement of participant `prefix` with its unicast locators, received from
    // address `from` (unknown: all zero). Its first one starts its window (with copies on);
    // later ones add locators to it but do not extend it.
    void on_announcement(const std::array<std::uint8_t, 12>& prefix, const std::vector<Udp4Endpoint>& unicast,
                         TimePoint now, std::array<std::uint8_t, 4> from = {});

    // Which of `destinations` (their indices) get params().copies - 1 extra copies of a datagram
    // of `size` bytes now: those in a bring-up window whose budget still pays for them (the
    // destination's own bring-up first, then this participant's), one per participant (the
    // address it was heard from, else its first).
    std::vector<std::size_t> copy_to(std::size_t size, const std::vector<Udp4Endpoint>& destinations, TimePoint now);

    // Which of `destinations` (their indices) may reach participant `prefix`: those it
    // announced, and those no other participant announced (a multicast group, a peer not heard);
    // all of them while `prefix` has not been heard.
    std::vector<std::size_t> reaching(const std::array<std::uint8_t, 12>& prefix,
                                      const std::vector<Udp4Endpoint>& destinations) const;

    const BringUpParams& params() const { return params_; }

    // What the copies cost, for a debug line when the transport closes.
    struct Stats {
        std::size_t copied = 0;       // datagrams sent more than once, counted per destination
        std::size_t extra_bytes = 0;  // of those extra copies
        std::size_t over_budget = 0;  // sent once inside a window: its budget was spent
    };
    const Stats& stats() const { return stats_; }

private:
    struct Budget {
        TimePoint until{0};
        std::size_t left = 0;
        bool open(TimePoint now) const { return now < until; }
    };
    struct Peer {
        TimePoint first_seen{0};
        Budget budget;
        std::vector<Udp4Endpoint> unicast;
        std::array<std::uint8_t, 4> heard_from{};
    };
    void forget_oldest();

    // Whether `budget` pays for `extra` bytes now; counts a window whose budget ran out.
    bool spend(Budget& budget, std::size_t extra, TimePoint now);

    BringUpParams params_;
    Stats stats_;
    Budget own_;
    std::map<std::array<std::uint8_t, 12>, Peer> peers_;
    std::map<Udp4Endpoint, std::array<std::uint8_t, 12>> by_endpoint_;  // the newest announcer of each
};

}  // namespace tritonz
