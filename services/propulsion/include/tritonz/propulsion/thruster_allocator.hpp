#pragma once
// Commanded 4-DOF effort (surge, sway, heave, yaw in [-1, 1]) to one effort per thruster, by the
// pseudo-inverse of the frame's wrench matrix. Each DOF is scaled so a full command on it alone
// drives its most loaded thruster to full; when DOFs combine past what the thrusters give, all
// efforts shrink together, so the vehicle still goes where the pilot pointed, only slower.

#include <Eigen/Core>

#include <array>
#include <vector>

#include "tritonz/common/frame.hpp"

namespace tritonz::propulsion {

enum class DofIndex { Surge = 0, Sway = 1, Heave = 2, Yaw = 3 };
const char* dof_name(DofIndex dof);  // "surge", ...

struct Allocation {
    Eigen::VectorXd efforts;   // per thruster, frame order, each in [-1, 1]
    bool saturated = false;    // the command was scaled down to fit
    bool unachievable_requested = false;  // a DOF the frame cannot produce was asked for
};

class ThrusterAllocator {
public:
    explicit ThrusterAllocator(const Frame& frame);

    Allocation allocate(const Eigen::Vector4d& command) const;
    // DOFs no combination of thrusters produces (for TritonZ: sway).
    const std::vector<DofIndex>& unachievable() const { return unachievable_; }
    bool achievable(DofIndex dof) const { return achievable_[static_cast<std::size_t>(dof)]; }
    std::size_t thruster_count() const { return static_cast<std::size_t>(mix_.rows()); }

private:
    Eigen::MatrixXd mix_;  // N x 4: pseudo-inverse with per-DOF scaling folded in
    std::array<bool, 4> achievable_{};
    std::vector<DofIndex> unachievable_;
};

}  // namespace tritonz::propulsion
