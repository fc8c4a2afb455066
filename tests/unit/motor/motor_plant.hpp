// Test plant: a brushless motor under six-step drive, its sensors, and the FPGA
// front end (the firmware's own hall capture reference model), integrated in double
// precision with sub-steps inside each 600 Hz tick. Test code only.
#pragma once

#include <cmath>
#include <cstdint>

extern "C" {
#include "motor/commutation.h"
#include "motor/hall_capture.h"
#include "motor/motor_channel.h"
}

namespace skuba_test {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTickS = 1.0 / 600.0;

struct MotorData {
    double km;      // N*m/A (= V*s/rad)
    double r;       // ohm
    double l;       // henry
    double j;       // kg*m^2, everything the motor turns
    double viscous; // N*m*s/rad
    double coulomb; // N*m
    int pole_pairs;
    int encoder_cpr; // 0: none
};

// EC45 flat 30 W (12 V winding): km 25.5 mN*m/A, R 1.2 ohm, L 0.56 mH, rotor 92.5 g*cm^2;
// J adds the wheel and a quarter of the robot's mass at the wheel radius
// (1.5 kg * 0.0254^2 / 4 = 2.4e-4 kg*m^2).
inline MotorData wheel_data() { return {0.0255, 1.2, 0.56e-3, 2.5e-4, 1.0e-5, 0.004, 8, 1440}; }
// EC16 15 W as configured (docs/motor_control.md, the simulator's values): km 10.05 mN*m/A,
// R 3.4 ohm, L 0.2 mH; rotor plus dribbler bar 1e-6 kg*m^2.
inline MotorData dribbler_data() { return {0.01005, 3.4, 0.2e-3, 1.0e-6, 2.0e-7, 0.0005, 1, 0}; }

class MotorPlant {
public:
    explicit MotorPlant(const MotorData &d, double battery_v = 14.8) : d_(d), vbat_(battery_v)
    {
        hall_capture_init(&hall_, HALL_CAPTURE_FILTER_DEFAULT, raw_hall());
    }

    // External load: a Coulomb (static and sliding) friction torque, N*m.
    double load_nm = 0.0;
    // Speed held by a dynamometer (for torque tests): when true w never changes.
    bool hold_speed = false;

    double speed() const { return w_; }
    double current() const { return i_; }
    double torque() const { return d_.km * i_; }
    void set_speed(double w) { w_ = w; }
    double battery_v() const { return vbat_; }

    // Applies the channel's command for one tick.
    void tick(uint8_t drive, uint16_t duty_clocks, int substeps = 100)
    {
        const double duty = duty_clocks / static_cast<double>(PWM_PERIOD_CLOCKS);
        const double sign = drive == MOTOR_DRIVE_FORWARD ? 1.0 : (drive == MOTOR_DRIVE_REVERSE ? -1.0 : 0.0);
        const double dt = kTickS / substeps;
        for (int s = 0; s < substeps; ++s) {
            const double emf = d_.km * w_;
            if (drive == MOTOR_DRIVE_OFF) {
                i_ = 0.0; // all gates off: no current path (back-EMF below the supply)
            } else {
                const double u = sign * duty * vbat_;
                const double tau_e = d_.l / d_.r;
                const double i_inf = (u - emf) / d_.r;
                i_ = i_inf + (i_ - i_inf) * std::exp(-dt / tau_e);
            }
            if (!hold_speed) {
                const double tm = d_.km * i_ - d_.viscous * w_;
                const double fr = d_.coulomb + load_nm;
                double wn;
                if (std::fabs(w_) < 1e-9) {
                    wn = std::fabs(tm) <= fr ? 0.0 : w_ + (tm - std::copysign(fr, tm)) / d_.j * dt;
                } else {
                    wn = w_ + (tm - std::copysign(fr, w_)) / d_.j * dt;
                    if ((wn > 0) != (w_ > 0)) {
                        wn = 0.0; // friction stops, never reverses
                    }
                }
                w_ = wn;
            }
            theta_ += w_ * dt;
            time_us_ += dt * 1e6;
            hall_capture_step(&hall_, raw_hall(), static_cast<uint32_t>(std::llround(time_us_)));
        }
    }

    motor_channel_input_t sensors() const
    {
        motor_channel_input_t in{};
        in.hall = hall_.out.hall;
        in.invalid_hall = hall_.out.invalid_hall;
        in.hall_bad_transitions = hall_.out.bad_transitions;
        in.hall_edges = hall_.out.edges;
        in.hall_last_edge_us = hall_.out.last_edge_us;
        in.hall_edge_period_us = hall_.out.edge_period_us;
        if (d_.encoder_cpr > 0) {
            const double counts = std::floor(theta_ / (2 * kPi) * d_.encoder_cpr);
            in.encoder_count = static_cast<uint16_t>(static_cast<int64_t>(counts) & 0xFFFF);
        }
        const double adc = 2048.0 + i_ * 1000.0 / 5.0;
        in.current_adc = static_cast<uint16_t>(std::lround(std::fmin(4095.0, std::fmax(0.0, adc))));
        in.battery_mv = static_cast<uint16_t>(std::lround(vbat_ * 1000.0));
        in.time_us = static_cast<uint32_t>(std::llround(time_us_));
        return in;
    }

private:
    uint8_t raw_hall() const
    {
        // Sector k spans electrical angles [30 + 60k, 90 + 60k) degrees.
        const double deg = std::fmod(theta_ * d_.pole_pairs * 180.0 / kPi, 360.0);
        double a = deg - 30.0;
        while (a < 0)
            a += 360.0;
        const int sector = static_cast<int>(a / 60.0) % 6;
        return commutation_hall_of_sector(static_cast<uint8_t>(sector));
    }

    MotorData d_;
    double vbat_;
    double i_ = 0.0, w_ = 0.0, theta_ = 0.0, time_us_ = 1000.0;
    hall_capture_t hall_{};
};

inline double q16_to_d(int32_t v) { return v / 65536.0; }
inline int32_t d_to_q16(double v) { return static_cast<int32_t>(std::lround(v * 65536.0)); }

} // namespace skuba_test
