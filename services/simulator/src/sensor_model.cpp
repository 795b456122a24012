#include "tritonz/sim/sensor_model.hpp"

#include <algorithm>
#include <cmath>

namespace tritonz::sim {

SensorModelParams load_sensor_model_params(const ConfigSection& root) {
    SensorModelParams p;
    const auto b = root.section("battery");
    p.pack = load_battery_pack(b);
    p.start_pct = b.number("start_pct", p.start_pct, 0, 100);
    p.idle_current_a = b.number("idle_current_a", p.idle_current_a, 0, 50);
    p.thruster_full_current_a = b.number("thruster_full_current_a", p.thruster_full_current_a, 0, 50);
    const auto h = root.section("hull");
    p.water_temperature_c = h.number("water_temperature_c", p.water_temperature_c, -2, 40);
    p.hull_rise_c_per_a = h.number("rise_c_per_a", p.hull_rise_c_per_a, 0, 20);
    p.hull_time_constant_s = h.number("time_constant_s", p.hull_time_constant_s, 1, 7200);
    p.hull_humidity_pct = h.number("humidity_pct", p.hull_humidity_pct, 0, 100);
    p.flooding_humidity_per_s = h.number("flooding_humidity_per_s", p.flooding_humidity_per_s, 0.01, 100);
    const auto g = root.section("gripper_servo");
    p.servo_closed_us = static_cast<std::uint16_t>(g.integer("closed_us", p.servo_closed_us, 500, 2500));
    p.servo_open_us = static_cast<std::uint16_t>(g.integer("open_us", p.servo_open_us, 500, 2500));
    if (p.servo_open_us == p.servo_closed_us) {
        g.fail("open_us", "must differ from closed_us");
    }
    p.servo_travel_s = g.number("travel_s", p.servo_travel_s, 0.05, 10);
    return p;
}

SensorModel::SensorModel(SensorModelParams p)
    : p_(p),
      curve_(BatteryCurve::typical_lipo(p.pack.cells)),
      charge_pct_(p.start_pct),
      hull_c_(p.water_temperature_c + p.hull_rise_c_per_a * p.idle_current_a),
      humidity_(p.hull_humidity_pct) {}

void SensorModel::set_charge_pct(double pct) { charge_pct_ = std::clamp(pct, 0.0, 100.0); }

double SensorModel::battery_v() const {
    return std::max(0.0, curve_.voltage_at(charge_pct_) - current_a_ * p_.pack.internal_resistance_ohm);
}

void SensorModel::step(double dt, const std::vector<double>& efforts) {
    current_a_ = p_.idle_current_a;
    for (const double e : efforts) {
        current_a_ += p_.thruster_full_current_a * std::pow(std::min(1.0, std::abs(e)), 1.5);
    }
    charge_pct_ = std::max(0.0, charge_pct_ - 100.0 * current_a_ * dt / 3600.0 / p_.pack.capacity_ah);

    const double hull_target = p_.water_temperature_c + p_.hull_rise_c_per_a * current_a_;
    hull_c_ += (hull_target - hull_c_) * std::min(1.0, dt / p_.hull_time_constant_s);
    if (flooding_) {
        humidity_ = std::min(100.0, humidity_ + p_.flooding_humidity_per_s * dt);
    }

    if (gripper_pulse_ != 0) {
        const double target = std::clamp((gripper_pulse_ - static_cast<double>(p_.servo_closed_us)) /
                                             (p_.servo_open_us - static_cast<double>(p_.servo_closed_us)),
                                         0.0, 1.0);
        const double step = dt / p_.servo_travel_s;
        double next = gripper_ + std::clamp(target - gripper_, -step, step);
        if (object_ > 0 && gripper_ >= object_ && next < object_) {
            next = object_;  // the jaws meet the object and go no further
        }
        gripper_ = next;
    }
}

}  // namespace tritonz::sim
