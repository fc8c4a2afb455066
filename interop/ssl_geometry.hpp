// The field, the cameras and the ball models in the league's geometry message
// (SSL_GeometryData, millimetres) and back (common/field_geometry.hpp, metres).
#pragma once

#include <optional>
#include <vector>

#include "common/field_geometry.hpp"
#include "interop/ssl_facts.hpp"
#include "ssl_vision_geometry.pb.h"

namespace skuba::interop {

// FieldGeometry -> SSL_GeometryFieldSize: sizes in mm, the field lines and arcs with
// the names and types that SSL-Vision gives them.
void to_ssl(const FieldGeometry &field, SSL_GeometryFieldSize &out);
void to_ssl(const DownwardCamera &camera, SSL_GeometryCameraCalibration &out);
void to_ssl(const BallModels &models, SSL_GeometryModels &out);
SSL_GeometryData make_geometry(const FieldGeometry &field, const std::vector<DownwardCamera> &cameras,
                               const std::optional<BallModels> &models);

// SSL_GeometryFieldSize -> FieldGeometry (mm -> m). Sizes the message leaves out keep the
// values of `defaults`; the centre circle and the penalty area are also read from the
// lines and arcs when the explicit fields are missing.
FieldGeometry from_ssl(const SSL_GeometryFieldSize &field, const FieldGeometry &defaults = {});

// Where a calibrated camera sees a point on the carpet plane z = z_m (mm in, px out):
// the pinhole model of the calibration, without distortion.
struct Pixel {
    double x;
    double y;
};
Pixel project(const SSL_GeometryCameraCalibration &calib, double x_mm, double y_mm, double z_mm);

} // namespace skuba::interop
