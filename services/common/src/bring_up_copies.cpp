#include "tritonz/common/bring_up_copies.hpp"

#include <algorithm>

namespace tritonz {

BringUpCopies::BringUpCopies(BringUpParams params, TimePoint created) : params_(params) {
    params_.copies = std::max(1, params_.copies);
    own_ = {created + params_.window, params_.budget_bytes};
}

void BringUpCopies::on_announcement(const std::array<std::uint8_t, 12>& prefix, const std::vector<Udp4Endpoint>& unicast,
                                    TimePoint now) {
    if (params_.copies <= 1) {
        return;
    }
    auto it = peers_.find(prefix);
    if (it == peers_.end()) {
        if (peers_.size() >= kMaxPeers) {
            forget_oldest();
        }
        it = peers_.emplace(prefix, Peer{now, {now + params_.window, params_.budget_bytes}, {}}).first;
    }
    for (const auto& e : unicast) {
        if (std::find(it->second.unicast.begin(), it->second.unicast.end(), e) == it->second.unicast.end()) {
            it->second.unicast.push_back(e);
        }
        // A port a participant that exited used before: the new announcer owns it now.
        by_endpoint_[e] = prefix;
    }
}

int BringUpCopies::copies_for(std::size_t size, const std::vector<Udp4Endpoint>& destinations, TimePoint now) {
    if (params_.copies <= 1 || size > params_.max_datagram) {
        return 1;
    }
    const std::size_t extra = size * static_cast<std::size_t>(params_.copies - 1);
    if (own_.wants(extra, now)) {
        own_.left -= extra;
        return params_.copies;
    }
    for (const auto& d : destinations) {
        const auto owner = by_endpoint_.find(d);
        if (owner == by_endpoint_.end()) {
            continue;
        }
        const auto peer = peers_.find(owner->second);
        if (peer != peers_.end() && peer->second.budget.wants(extra, now)) {
            peer->second.budget.left -= extra;
            return params_.copies;
        }
    }
    return 1;
}

void BringUpCopies::forget_oldest() {
    const auto oldest = std::min_element(peers_.begin(), peers_.end(), [](const auto& a, const auto& b) {
        return a.second.first_seen < b.second.first_seen;
    });
    std::erase_if(by_endpoint_, [&](const auto& kv) { return kv.second == oldest->first; });
    peers_.erase(oldest);
}

}  // namespace tritonz
