// Table 2 of the paper with every wheel controller on every carpet, firmware in the loop
// (experiments/table2.hpp, the runs of `skuba-experiment table2`): four trapezoids x three
// carpets x three controllers (velocity PI, torque PI with eq. 11, torque PI with the exact
// inversion of eq. 8), open loop as in the paper.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "common/constants.hpp"
#include "experiments/table2.hpp"

namespace skuba::experiments {
namespace {

// One run per (case, carpet, controller), shared by the tests (36 runs of ~3 s simulated).
const std::vector<Table2Result> &matrix()
{
    static const std::vector<Table2Result> runs = [] {
        std::vector<Table2Result> v;
        for (const Table2Case &c : kTable2Cases) {
            for (int carpet = 0; carpet < 3; ++carpet) {
                for (WheelController ctl : kControllers) {
                    v.push_back(run_table2(c, carpet, ctl));
                }
            }
        }
        return v;
    }();
    return runs;
}

TEST(HilTable2Controllers,
     EveryCaseEndsWithinTheCreepShortfallOf3MetresOnItsLineStoppedWithEveryControllerOnEveryCarpet)
{
    const double d = Table2Options{}.distance_m;
    for (const Table2Result &r : matrix()) {
        SCOPED_TRACE(table2_csv_row(r));
        // The speed loops hold the wheels' rim travel to the commanded 3 m; the chassis
        // falls short by the rubber's creep: cruise_creep_ratio() (0.3 %, 0.7 % and 1.8 %
        // on the three carpets) plus, while accelerating and braking at a, the creep of the
        // inertial force m a / 4 per wheel, which braking does not give back exactly
        // (loads shift to the other wheels): 10 mm per m/s^2 (measured <= 7 mm per m/s^2).
        // A run whose wheels slide (rim slip above 0.1 m/s: case 1 on carpet 0, whose
        // 3 m/s^2 takes the front wheels, unloaded by the braking robot's pitch, to their
        // traction limit) loses more, and how much depends on the slides' timing: twice
        // the margins (measured: 44 mm short, 0.37 m off the line, 0.114 rad).
        const bool slides = r.max_slip_m_s > 0.1;
        const double expected = d * (1.0 - cruise_creep_ratio(r.carpet));
        EXPECT_GT(r.along_m, expected - (slides ? 0.020 : 0.010) * r.c.accel_m_s2);
        EXPECT_LT(r.along_m, d + 0.005);
        // Open loop, the path drifts with the unequal creep of the four wheels (measured
        // <= 0.16 m and 0.046 rad without sliding, cases 1 and 2 on carpets 1 and 2 the
        // most): the run still ends within 0.1 of its length from its line (0.15 when
        // sliding), with the heading within 0.1 rad (0.15), stopped, on the field.
        EXPECT_LT(r.path_max_m, (slides ? 0.15 : 0.1) * d);
        EXPECT_LT(std::abs(r.final_heading_error_rad), slides ? 0.15 : 0.1);
        EXPECT_LT(r.end_speed_m_s, 0.01);
        EXPECT_GT(r.field_margin_m, 0.09);
        // The wheels follow their set-points: RMS error below 5 % of the cruise wheel
        // speed (|sin 315 deg| v / r: 55.7 rad/s in case 1) plus one encoder count per
        // tick's worth of quantisation in the loop (2.6 rad/s / 2).
        const double wheel_cruise = std::sin(kPi / 4.0) * r.c.cruise_m_s / 0.0254;
        EXPECT_LT(r.wheel_error_rad_s.accelerating, 0.05 * wheel_cruise + 1.3);
        EXPECT_LT(r.wheel_error_rad_s.cruising, 0.05 * wheel_cruise + 1.3);
        EXPECT_LT(r.wheel_error_rad_s.braking, 0.05 * wheel_cruise + 1.3);
    }
}

// The paper (Figs. 10-11): with torque control the paths on the three carpets stay close,
// with velocity control they spread. In this plant, below the traction limit, they spread
// equally: the carpet enters as a load torque on each wheel (rolling resistance, roller
// drag, the inertial force) and as creep, and both loops reject the load torque with the
// same proportional and integral gains in torque units (the velocity PI's duty gains times
// the stall torque equal the torque PI's); they differ only by the back-EMF feed-forward
// km^2/R * phi_dot, which does not depend on the carpet. The creep, which sets the path, is
// the same for any loop that holds the wheel speeds. So in cases 2-4 the spread across
// carpets agrees between the controllers within 20 % plus 5 mm (measured 6 %). In case 1
// the wheels slide on carpet 0, and the torque loops, without the back-EMF's damping of a
// sliding wheel, slide further: their spread is not smaller than the velocity PI's but
// larger (measured 0.18-0.21 m against 0.11 m; docs/results.md, Table 2).
TEST(HilTable2Controllers,
     BelowTheTractionLimitPathSpreadAcrossCarpetsIsTheSameForAllControllersAndAtItTorqueControlSpreadsNoLess)
{
    for (const Table2Case &c : kTable2Cases) {
        std::map<WheelController, std::vector<double>> ends;
        bool slides = false;
        for (const Table2Result &r : matrix()) {
            if (r.c.number == c.number) {
                ends[r.controller].push_back(r.path_max_m);
                slides = slides || r.max_slip_m_s > 0.1;
            }
        }
        auto spread = [&](WheelController ctl) {
            const std::vector<double> &v = ends[ctl];
            return *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
        };
        const double velocity = spread(WheelController::VelocityPi);
        EXPECT_EQ(slides, c.number == 1) << "case " << c.number;
        for (WheelController ctl : {WheelController::TorquePiEq11, WheelController::TorquePiExact}) {
            if (slides) {
                EXPECT_GT(spread(ctl), velocity) << "case " << c.number << " " << controller_name(ctl);
            } else {
                EXPECT_NEAR(spread(ctl), velocity, 0.2 * velocity + 0.005)
                    << "case " << c.number << " " << controller_name(ctl);
            }
        }
    }
}

} // namespace
} // namespace skuba::experiments
