#pragma once
// The vehicle frame: where each thruster sits and where it pushes. Propulsion builds its
// allocation matrix from it and the simulator its thrust model, so both read the same file.

#include <Eigen/Core>

#include <string>
#include <vector>

#include "tritonz/common/config.hpp"

namespace tritonz {

struct ThrusterGeometry {
    std::string name;
    Eigen::Vector3d position_m;  // body frame: x forward, y starboard, z down, from the centre of mass
    Eigen::Vector3d direction;   // unit vector of positive thrust, body frame
};

struct Frame {
    std::string name;
    std::vector<ThrusterGeometry> thrusters;

    // 4 x N: surge force, sway force, heave force, yaw moment per unit thrust of each thruster.
    Eigen::Matrix<double, 4, Eigen::Dynamic> wrench_matrix() const;
    int index_of(const std::string& thruster) const;  // -1 when absent
};

Frame load_frame(const ConfigSection& section);
Frame load_frame_file(const std::string& path);

}  // namespace tritonz
