#pragma once
// What the vehicle's own sensors would measure, for the services' sim backends: the battery
// drains with the current the thrusters draw and sags under it; the hull warms above the water
// with the electronics' heat; water let into the hull wets the leak probe and raises the
// humidity; the gripper servo follows its pulse at the servo's speed and stops on an object.
// Pure computation, stepped by the simulator node; tests step it faster than real time.

#include <cstdint>
#include <vector>

#include "tritonz/common/battery_curve.hpp"
#include "tritonz/common/config.hpp"

namespace tritonz::sim {

struct SensorModelParams {
    BatteryPack pack;
    double start_pct = 100;
    double idle_current_a = 1.2;          // Pi, camera, ESCs idling
    double thruster_full_current_a = 2.0; // one thruster at full effort; draw goes as |effort|^1.5
    double water_temperature_c = 18;
    double hull_rise_c_per_a = 2.5;       // the hull settles this far above the water per amp drawn
    double hull_time_constant_s = 300;
    double hull_humidity_pct = 45;        // dry hull, sealed at the surface
    double flooding_humidity_per_s = 1.5;
    std::uint16_t servo_closed_us = 1100;
    std::uint16_t servo_open_us = 1900;
    double servo_travel_s = 0.6;          // full travel at the servo's own speed
};

SensorModelParams load_sensor_model_params(const ConfigSection& root);

class SensorModel {
public:
    explicit SensorModel(SensorModelParams p);
    // `efforts`: what the thrusters are being driven at now, [-1, 1].
    void step(double dt, const std::vector<double>& efforts);
    void set_gripper_pulse(std::uint16_t pulse_us) { gripper_pulse_ = pulse_us; }
    void set_flooding(bool flooding) { flooding_ = flooding; }
    void set_charge_pct(double pct);
    void set_gripper_object(double position) { object_ = position; }  // <= 0: none

    double charge_pct() const { return charge_pct_; }
    double current_a() const { return current_a_; }
    double battery_v() const;
    double hull_temperature_c() const { return hull_c_; }
    double hull_humidity_pct() const { return humidity_; }
    bool leak_probe_wet() const { return flooding_; }
    double gripper_position() const { return gripper_; }
    bool gripper_contact() const { return object_ > 0 && gripper_ <= object_ + 1e-9; }

private:
    SensorModelParams p_;
    BatteryCurve curve_;
    double charge_pct_;
    double current_a_ = 0;
    double hull_c_;
    double humidity_;
    bool flooding_ = false;
    std::uint16_t gripper_pulse_ = 0;  // 0: no pulse yet, the servo stays where it is
    double gripper_ = 1.0;
    double object_ = 0;
};

}  // namespace tritonz::sim
