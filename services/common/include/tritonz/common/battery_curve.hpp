#pragma once
// A LiPo pack's resting voltage against its remaining charge, both ways: the simulator drains a
// pack along it, sensing reads the charge back from a measured voltage. The default is a typical
// LiPo cell's curve, 3 cells in series: the paper's packs (12.5 V full, 2 x 2200 mAh, ~45 min).

#include <utility>
#include <vector>

#include "tritonz/common/config.hpp"

namespace tritonz {

class BatteryCurve {
public:
    struct Point {
        double pct;     // remaining charge, 0-100
        double cell_v;  // resting voltage of one cell
    };
    // Points in rising charge and voltage; throws std::invalid_argument otherwise.
    BatteryCurve(std::vector<Point> points, int cells);
    static BatteryCurve typical_lipo(int cells);

    double voltage_at(double pct) const;      // pack volts, resting
    double remaining_at(double volts) const;  // 0-100, clamped at both ends
    int cells() const { return cells_; }

private:
    std::vector<Point> points_;
    int cells_;
};

struct BatteryPack {
    int cells = 3;
    double capacity_ah = 4.4;            // two 2200 mAh packs in parallel
    double internal_resistance_ohm = 0.04;  // the sag under load that the resting curve leaves out
};

// `battery:` keys shared by the simulator's pack and sensing's reading of it: cells,
// capacity_mah, internal_resistance_ohm.
BatteryPack load_battery_pack(const ConfigSection& section);

}  // namespace tritonz
