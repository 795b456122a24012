#include "tritonz/propulsion/thruster_allocator.hpp"

#include <Eigen/QR>
#include <cmath>

namespace tritonz::propulsion {

const char* dof_name(DofIndex dof) {
    switch (dof) {
        case DofIndex::Surge: return "surge";
        case DofIndex::Sway: return "sway";
        case DofIndex::Heave: return "heave";
        case DofIndex::Yaw: return "yaw";
    }
    return "?";
}

namespace {
constexpr double kTolerance = 1e-9;
}

ThrusterAllocator::ThrusterAllocator(const Frame& frame) {
    const Eigen::MatrixXd b = frame.wrench_matrix();
    const Eigen::MatrixXd pinv = b.completeOrthogonalDecomposition().pseudoInverse();
    mix_ = Eigen::MatrixXd::Zero(pinv.rows(), 4);
    for (int dof = 0; dof < 4; ++dof) {
        const Eigen::Vector4d unit = Eigen::Vector4d::Unit(dof);
        // Reachable when the pseudo-inverse's answer actually produces the DOF.
        const bool reachable = (b * (pinv * unit) - unit).norm() < 1e-6;
        achievable_[static_cast<std::size_t>(dof)] = reachable;
        if (!reachable) {
            unachievable_.push_back(static_cast<DofIndex>(dof));
            continue;  // its column stays zero: never fake a DOF with the others
        }
        const Eigen::VectorXd column = pinv.col(dof);
        const double peak = column.cwiseAbs().maxCoeff();
        mix_.col(dof) = peak > kTolerance ? Eigen::VectorXd(column / peak) : column;
    }
}

Allocation ThrusterAllocator::allocate(const Eigen::Vector4d& command) const {
    Allocation a;
    for (int dof = 0; dof < 4; ++dof) {
        if (!achievable_[static_cast<std::size_t>(dof)] && std::abs(command(dof)) > kTolerance) {
            a.unachievable_requested = true;
        }
    }
    a.efforts = mix_ * command;
    const double peak = a.efforts.cwiseAbs().maxCoeff();
    if (peak > 1.0 + kTolerance) {
        a.efforts /= peak;
        a.saturated = true;
    }
    return a;
}

}  // namespace tritonz::propulsion
