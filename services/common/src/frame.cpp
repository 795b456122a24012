#include "tritonz/common/frame.hpp"

#include <Eigen/Geometry>

namespace tritonz {

Eigen::Matrix<double, 4, Eigen::Dynamic> Frame::wrench_matrix() const {
    Eigen::Matrix<double, 4, Eigen::Dynamic> b(4, static_cast<Eigen::Index>(thrusters.size()));
    for (std::size_t i = 0; i < thrusters.size(); ++i) {
        const auto& t = thrusters[i];
        const Eigen::Vector3d moment = t.position_m.cross(t.direction);
        b.col(static_cast<Eigen::Index>(i)) << t.direction.x(), t.direction.y(), t.direction.z(), moment.z();
    }
    return b;
}

int Frame::index_of(const std::string& thruster) const {
    for (std::size_t i = 0; i < thrusters.size(); ++i) {
        if (thrusters[i].name == thruster) {
            return static_cast<int>(i);
        }
    }
    return -1;
}

Frame load_frame(const ConfigSection& section) {
    Frame frame;
    frame.name = section.text("name", "unnamed");
    const auto items = section.list("thrusters");
    if (items.empty()) {
        section.fail("thrusters", "must list at least one thruster");
    }
    if (items.size() > 12) {
        section.fail("thrusters", "at most 12 thrusters are supported");
    }
    for (const auto& item : items) {
        ThrusterGeometry t;
        t.name = item.text("name", "");
        if (t.name.empty() || t.name.size() > 15) {
            item.fail("name", "must be a name of 1 to 15 characters");
        }
        if (frame.index_of(t.name) >= 0) {
            item.fail("name", "thruster '" + t.name + "' is listed twice");
        }
        const auto p = item.numbers("position_m", 3, -5.0, 5.0);
        const auto d = item.numbers("direction", 3, -1.0, 1.0);
        t.position_m = Eigen::Vector3d(p[0], p[1], p[2]);
        const Eigen::Vector3d dir(d[0], d[1], d[2]);
        if (dir.norm() < 1e-6) {
            item.fail("direction", "must not be the zero vector");
        }
        t.direction = dir.normalized();
        frame.thrusters.push_back(t);
    }
    return frame;
}

Frame load_frame_file(const std::string& path) {
    const auto root = ConfigSection::load_file(path);
    Frame frame = load_frame(root);
    root.reject_unknown_keys();
    return frame;
}

}  // namespace tritonz
