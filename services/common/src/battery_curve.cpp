#include "tritonz/common/battery_curve.hpp"

#include <algorithm>
#include <stdexcept>

namespace tritonz {

BatteryCurve::BatteryCurve(std::vector<Point> points, int cells) : points_(std::move(points)), cells_(cells) {
    if (points_.size() < 2 || cells_ < 1) {
        throw std::invalid_argument("a battery curve needs two points and at least one cell");
    }
    for (std::size_t i = 1; i < points_.size(); ++i) {
        if (points_[i].pct <= points_[i - 1].pct || points_[i].cell_v <= points_[i - 1].cell_v) {
            throw std::invalid_argument("battery curve points must rise in both charge and voltage");
        }
    }
}

BatteryCurve BatteryCurve::typical_lipo(int cells) {
    // Resting cell voltage by charge, as LiPo makers publish it: steep at both ends, flat between.
    return BatteryCurve({{0, 3.27}, {5, 3.61}, {10, 3.69}, {20, 3.73}, {30, 3.77}, {40, 3.80}, {50, 3.84},
                         {60, 3.87}, {70, 3.95}, {80, 4.02}, {90, 4.11}, {100, 4.20}},
                        cells);
}

double BatteryCurve::voltage_at(double pct) const {
    pct = std::clamp(pct, points_.front().pct, points_.back().pct);
    auto hi = std::lower_bound(points_.begin(), points_.end(), pct, [](const Point& p, double v) { return p.pct < v; });
    if (hi == points_.begin()) {
        return hi->cell_v * cells_;
    }
    const auto lo = hi - 1;
    const double t = (pct - lo->pct) / (hi->pct - lo->pct);
    return (lo->cell_v + t * (hi->cell_v - lo->cell_v)) * cells_;
}

double BatteryCurve::remaining_at(double volts) const {
    const double cell = volts / cells_;
    if (cell <= points_.front().cell_v) {
        return points_.front().pct;
    }
    if (cell >= points_.back().cell_v) {
        return points_.back().pct;
    }
    auto hi = std::lower_bound(points_.begin(), points_.end(), cell, [](const Point& p, double v) { return p.cell_v < v; });
    const auto lo = hi - 1;
    const double t = (cell - lo->cell_v) / (hi->cell_v - lo->cell_v);
    return lo->pct + t * (hi->pct - lo->pct);
}

BatteryPack load_battery_pack(const ConfigSection& s) {
    BatteryPack p;
    p.cells = static_cast<int>(s.integer("cells", p.cells, 1, 12));
    p.capacity_ah = s.number("capacity_mah", p.capacity_ah * 1000.0, 100.0, 100000.0) / 1000.0;
    p.internal_resistance_ohm = s.number("internal_resistance_ohm", p.internal_resistance_ohm, 0.0, 1.0);
    return p;
}

}  // namespace tritonz
