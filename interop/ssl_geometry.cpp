#include "interop/ssl_geometry.hpp"

#include <cmath>
#include <string>

#include "common/constants.hpp"

namespace skuba::interop {

namespace {

int mm(double m) { return static_cast<int>(std::lround(m * kMmPerM)); }
float mmf(double m) { return static_cast<float>(m * kMmPerM); }

void line(SSL_GeometryFieldSize &f, const char *name, SSL_FieldShapeType type, double x1, double y1,
          double x2, double y2, double thickness_m)
{
    SSL_FieldLineSegment *l = f.add_field_lines();
    l->set_name(name);
    l->mutable_p1()->set_x(mmf(x1));
    l->mutable_p1()->set_y(mmf(y1));
    l->mutable_p2()->set_x(mmf(x2));
    l->mutable_p2()->set_y(mmf(y2));
    l->set_thickness(mmf(thickness_m));
    l->set_type(type);
}

void arc(SSL_GeometryFieldSize &f, const char *name, SSL_FieldShapeType type, double cx, double cy, double r,
         double a1, double a2, double thickness_m)
{
    SSL_FieldCircularArc *a = f.add_field_arcs();
    a->set_name(name);
    a->mutable_center()->set_x(mmf(cx));
    a->mutable_center()->set_y(mmf(cy));
    a->set_radius(mmf(r));
    a->set_a1(static_cast<float>(a1));
    a->set_a2(static_cast<float>(a2));
    a->set_thickness(mmf(thickness_m));
    a->set_type(type);
}

const SSL_FieldLineSegment *find_line(const SSL_GeometryFieldSize &f, SSL_FieldShapeType type,
                                      const char *name)
{
    for (const SSL_FieldLineSegment &l : f.field_lines()) {
        if ((l.has_type() && l.type() == type) || l.name() == name) {
            return &l;
        }
    }
    return nullptr;
}

} // namespace

void to_ssl(const FieldGeometry &g, SSL_GeometryFieldSize &f)
{
    f.Clear();
    const double hl = g.half_length_m();
    const double hw = g.half_width_m();
    const double t = g.line_width_m;
    f.set_field_length(mm(g.length_m));
    f.set_field_width(mm(g.width_m));
    f.set_goal_width(mm(g.goal_width_m));
    f.set_goal_depth(mm(g.goal_depth_m));
    f.set_boundary_width(mm(g.boundary_width_m));
    f.set_center_circle_radius(mm(g.center_circle_radius_m));
    f.set_line_thickness(mm(t));
    f.set_goal_center_to_penalty_mark(mm(g.penalty_mark_distance_m));
    f.set_goal_height(mm(g.goal_height_m));
    f.set_ball_radius(mmf(g.ball_radius_m));
    f.set_max_robot_radius(mmf(g.robot_radius_m));

    line(f, "TopTouchLine", TopTouchLine, -hl, hw, hl, hw, t);
    line(f, "BottomTouchLine", BottomTouchLine, -hl, -hw, hl, -hw, t);
    line(f, "LeftGoalLine", LeftGoalLine, -hl, -hw, -hl, hw, t);
    line(f, "RightGoalLine", RightGoalLine, hl, -hw, hl, hw, t);
    line(f, "HalfwayLine", HalfwayLine, 0.0, -hw, 0.0, hw, t);
    line(f, "CenterLine", CenterLine, -hl, 0.0, hl, 0.0, t);
    arc(f, "CenterCircle", CenterCircle, 0.0, 0.0, g.center_circle_radius_m, 0.0, kTwoPi, t);

    if (g.defense_shape == DefenseAreaShape::Rectangle) {
        const double d = g.defense_depth_m;
        const double w = 0.5 * g.defense_width_m;
        f.set_penalty_area_depth(mm(d));
        f.set_penalty_area_width(mm(g.defense_width_m));
        line(f, "LeftPenaltyStretch", LeftPenaltyStretch, -hl + d, -w, -hl + d, w, t);
        line(f, "RightPenaltyStretch", RightPenaltyStretch, hl - d, -w, hl - d, w, t);
        line(f, "LeftFieldLeftPenaltyStretch", LeftFieldLeftPenaltyStretch, -hl, -w, -hl + d, -w, t);
        line(f, "LeftFieldRightPenaltyStretch", LeftFieldRightPenaltyStretch, -hl, w, -hl + d, w, t);
        line(f, "RightFieldLeftPenaltyStretch", RightFieldLeftPenaltyStretch, hl, -w, hl - d, -w, t);
        line(f, "RightFieldRightPenaltyStretch", RightFieldRightPenaltyStretch, hl, w, hl - d, w, t);
    } else {
        // The 2011 defence area: a stretch parallel to the goal line and two quarter circles
        // (ssl-vision's names of that era).
        const double r = g.defense_radius_m;
        const double s = 0.5 * g.defense_stretch_m;
        f.set_penalty_area_depth(mm(r));
        f.set_penalty_area_width(mm(2.0 * r + g.defense_stretch_m));
        line(f, "LeftPenaltyStretch", LeftPenaltyStretch, -hl + r, -s, -hl + r, s, t);
        line(f, "RightPenaltyStretch", RightPenaltyStretch, hl - r, -s, hl - r, s, t);
        arc(f, "LeftFieldLeftPenaltyArc", Undefined, -hl, s, r, 0.0, 0.5 * kPi, t);
        arc(f, "LeftFieldRightPenaltyArc", Undefined, -hl, -s, r, 1.5 * kPi, kTwoPi, t);
        arc(f, "RightFieldLeftPenaltyArc", Undefined, hl, -s, r, kPi, 1.5 * kPi, t);
        arc(f, "RightFieldRightPenaltyArc", Undefined, hl, s, r, 0.5 * kPi, kPi, t);
    }
}

void to_ssl(const DownwardCamera &c, SSL_GeometryCameraCalibration &out)
{
    out.Clear();
    out.set_camera_id(static_cast<unsigned>(c.camera_id));
    out.set_focal_length(static_cast<float>(c.focal_length_px));
    out.set_principal_point_x(static_cast<float>(c.principal_x_px));
    out.set_principal_point_y(static_cast<float>(c.principal_y_px));
    out.set_distortion(0.0f);
    // Looking down: camera x = field x, camera y = -field y, camera z = -field z, a half
    // turn about x, quaternion (x, y, z, w) = (1, 0, 0, 0). t = -R C.
    out.set_q0(1.0f);
    out.set_q1(0.0f);
    out.set_q2(0.0f);
    out.set_q3(0.0f);
    out.set_tx(mmf(-c.centre_x_m));
    out.set_ty(mmf(c.centre_y_m));
    out.set_tz(mmf(c.height_m));
    out.set_derived_camera_world_tx(mmf(c.centre_x_m));
    out.set_derived_camera_world_ty(mmf(c.centre_y_m));
    out.set_derived_camera_world_tz(mmf(c.height_m));
    out.set_pixel_image_width(static_cast<unsigned>(c.image_width_px));
    out.set_pixel_image_height(static_cast<unsigned>(c.image_height_px));
}

void to_ssl(const BallModels &m, SSL_GeometryModels &out)
{
    out.Clear();
    SSL_BallModelStraightTwoPhase *s = out.mutable_straight_two_phase();
    s->set_acc_slide(m.acc_slide_m_s2);
    s->set_acc_roll(m.acc_roll_m_s2);
    s->set_k_switch(m.k_switch);
}

SSL_GeometryData make_geometry(const FieldGeometry &field, const std::vector<DownwardCamera> &cameras,
                               const std::optional<BallModels> &models)
{
    SSL_GeometryData g;
    to_ssl(field, *g.mutable_field());
    for (const DownwardCamera &c : cameras) {
        to_ssl(c, *g.add_calib());
    }
    if (models) {
        to_ssl(*models, *g.mutable_models());
    }
    return g;
}

FieldGeometry from_ssl(const SSL_GeometryFieldSize &f, const FieldGeometry &defaults)
{
    FieldGeometry g = defaults;
    auto m = [](double v) { return v / kMmPerM; };
    if (f.field_length() > 0) {
        g.length_m = m(f.field_length());
    }
    if (f.field_width() > 0) {
        g.width_m = m(f.field_width());
    }
    if (f.goal_width() > 0) {
        g.goal_width_m = m(f.goal_width());
    }
    if (f.goal_depth() > 0) {
        g.goal_depth_m = m(f.goal_depth());
    }
    if (f.boundary_width() >= 0) {
        g.boundary_width_m = m(f.boundary_width());
    }
    if (f.has_line_thickness() && f.line_thickness() > 0) {
        g.line_width_m = m(f.line_thickness());
    }
    if (f.has_goal_height() && f.goal_height() > 0) {
        g.goal_height_m = m(f.goal_height());
    }
    if (f.has_goal_center_to_penalty_mark() && f.goal_center_to_penalty_mark() > 0) {
        g.penalty_mark_distance_m = m(f.goal_center_to_penalty_mark());
    }
    if (f.has_ball_radius() && f.ball_radius() > 0.0f) {
        g.ball_radius_m = m(f.ball_radius());
    }
    if (f.has_max_robot_radius() && f.max_robot_radius() > 0.0f) {
        g.robot_radius_m = m(f.max_robot_radius());
    }
    if (f.has_center_circle_radius() && f.center_circle_radius() > 0) {
        g.center_circle_radius_m = m(f.center_circle_radius());
    } else {
        for (const SSL_FieldCircularArc &a : f.field_arcs()) {
            if ((a.has_type() && a.type() == CenterCircle) || a.name() == "CenterCircle") {
                g.center_circle_radius_m = m(a.radius());
            }
        }
    }
    if (f.has_penalty_area_depth() && f.has_penalty_area_width() && f.penalty_area_depth() > 0 &&
        f.penalty_area_width() > 0) {
        g.defense_shape = DefenseAreaShape::Rectangle;
        g.defense_depth_m = m(f.penalty_area_depth());
        g.defense_width_m = m(f.penalty_area_width());
    } else if (const SSL_FieldLineSegment *l = find_line(f, LeftPenaltyStretch, "LeftPenaltyStretch")) {
        // Older senders: the stretch parallel to the goal line gives depth and width.
        g.defense_shape = DefenseAreaShape::Rectangle;
        g.defense_depth_m = std::fabs(m(l->p1().x()) + g.half_length_m());
        g.defense_width_m = std::fabs(m(l->p2().y()) - m(l->p1().y()));
    }
    return g;
}

Pixel project(const SSL_GeometryCameraCalibration &c, double x_mm, double y_mm, double z_mm)
{
    // Rotation of the unit quaternion (q0, q1, q2 vector part, q3 scalar).
    const double qx = c.q0(), qy = c.q1(), qz = c.q2(), qw = c.q3();
    const double r00 = 1 - 2 * (qy * qy + qz * qz), r01 = 2 * (qx * qy - qz * qw),
                 r02 = 2 * (qx * qz + qy * qw);
    const double r10 = 2 * (qx * qy + qz * qw), r11 = 1 - 2 * (qx * qx + qz * qz),
                 r12 = 2 * (qy * qz - qx * qw);
    const double r20 = 2 * (qx * qz - qy * qw), r21 = 2 * (qy * qz + qx * qw),
                 r22 = 1 - 2 * (qx * qx + qy * qy);
    const double cx = r00 * x_mm + r01 * y_mm + r02 * z_mm + c.tx();
    const double cy = r10 * x_mm + r11 * y_mm + r12 * z_mm + c.ty();
    const double cz = r20 * x_mm + r21 * y_mm + r22 * z_mm + c.tz();
    return Pixel{c.principal_point_x() + c.focal_length() * cx / cz,
                 c.principal_point_y() + c.focal_length() * cy / cz};
}

} // namespace skuba::interop

namespace skuba::interop {

std::vector<DownwardCamera> simulator_cameras(const FieldGeometry &field, int cameras,
                                              double overlap_margin_m, double camera_height_m,
                                              double image_width_px, double image_height_px)
{
    std::vector<DownwardCamera> out;
    const int n = cameras < 1 ? 1 : cameras;
    const double x_max = field.half_length_m() + field.boundary_width_m;
    const double w = 2.0 * x_max / n;
    const double view_w = w + 2.0 * overlap_margin_m;
    for (int c = 0; c < n; ++c) {
        DownwardCamera d;
        d.camera_id = c;
        d.centre_x_m = -x_max + (c + 0.5) * w;
        d.centre_y_m = 0.0;
        d.height_m = camera_height_m;
        d.focal_length_px = image_width_px / view_w * camera_height_m;
        d.principal_x_px = 0.5 * image_width_px;
        d.principal_y_px = 0.5 * image_height_px;
        d.image_width_px = static_cast<int>(std::lround(image_width_px));
        d.image_height_px = static_cast<int>(std::lround(image_height_px));
        out.push_back(d);
    }
    return out;
}

} // namespace skuba::interop
