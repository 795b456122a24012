#include "tritonz/common/bring_up_copies.hpp"

#include <algorithm>

namespace tritonz {

BringUpCopies::BringUpCopies(BringUpParams params, TimePoint created) : params_(params) {
    params_.copies = std::max(1, params_.copies);
    own_ = {created + params_.window, params_.budget_bytes};
}

void BringUpCopies::on_announcement(const std::array<std::uint8_t, 12>& prefix, const std::vector<Udp4Endpoint>& unicast,
                                    TimePoint now, std::array<std::uint8_t, 4> from) {
    auto it = peers_.find(prefix);
    if (it == peers_.end()) {
        if (peers_.size() >= kMaxPeers) {
            forget_oldest();
        }
        it = peers_.emplace(prefix, Peer{now, {now + params_.window, params_.budget_bytes}, {}, {}}).first;
    }
    if (from != std::array<std::uint8_t, 4>{}) {
        it->second.heard_from = from;
    }
    for (const auto& e : unicast) {
        if (std::find(it->second.unicast.begin(), it->second.unicast.end(), e) == it->second.unicast.end()) {
            it->second.unicast.push_back(e);
        }
        // A port a participant that exited used before: the new announcer owns it now.
        by_endpoint_[e] = prefix;
    }
}

std::vector<std::size_t> BringUpCopies::reaching(const std::array<std::uint8_t, 12>& prefix,
                                                 const std::vector<Udp4Endpoint>& destinations) const {
    std::vector<std::size_t> out;
    const bool heard = peers_.count(prefix) != 0;
    for (std::size_t i = 0; i < destinations.size(); ++i) {
        const auto owner = by_endpoint_.find(destinations[i]);
        if (!heard || owner == by_endpoint_.end() || owner->second == prefix) {
            out.push_back(i);
        }
    }
    return out;
}

std::vector<std::size_t> BringUpCopies::copy_to(std::size_t size, const std::vector<Udp4Endpoint>& destinations,
                                                TimePoint now) {
    std::vector<std::size_t> out;
    if (params_.copies <= 1 || size > params_.max_datagram) {
        return out;
    }
    const std::size_t extra = size * static_cast<std::size_t>(params_.copies - 1);
    // Each destination's participant, and which one of its destinations gets the copies.
    std::vector<Peer*> owners(destinations.size(), nullptr);
    std::map<const Peer*, std::size_t> copied_at;
    for (std::size_t i = 0; i < destinations.size(); ++i) {
        const auto owner = by_endpoint_.find(destinations[i]);
        const auto peer = owner == by_endpoint_.end() ? peers_.end() : peers_.find(owner->second);
        if (peer == peers_.end()) {
            continue;
        }
        owners[i] = &peer->second;
        const auto [at, first] = copied_at.try_emplace(owners[i], i);
        const auto& heard = peer->second.heard_from;
        if (!first && destinations[at->second].address != heard && destinations[i].address == heard) {
            at->second = i;
        }
    }
    for (std::size_t i = 0; i < destinations.size(); ++i) {
        Peer* peer = owners[i];
        if (peer != nullptr && copied_at[peer] != i) {
            continue;  // its other address gets them
        }
        if ((peer != nullptr && spend(peer->budget, extra, now)) || spend(own_, extra, now)) {
            out.push_back(i);
            ++stats_.copied;
            stats_.extra_bytes += extra;
        }
    }
    return out;
}

bool BringUpCopies::spend(Budget& budget, std::size_t extra, TimePoint now) {
    if (!budget.open(now)) {
        return false;
    }
    if (budget.left < extra) {
        ++stats_.over_budget;
        return false;
    }
    budget.left -= extra;
    return true;
}

void BringUpCopies::forget_oldest() {
    const auto oldest = std::min_element(peers_.begin(), peers_.end(), [](const auto& a, const auto& b) {
        return a.second.first_seen < b.second.first_seen;
    });
    std::erase_if(by_endpoint_, [&](const auto& kv) { return kv.second == oldest->first; });
    peers_.erase(oldest);
}

}  // namespace tritonz
