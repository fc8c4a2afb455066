// Owning wrappers for ODE objects, and the process-wide ODE initialisation.
#pragma once

#include <memory>

#include <ode/ode.h>

namespace skuba::sim::ode {

// dInitODE2 / dCloseODE exactly once per process while any user holds a reference:
// every World holds one; the last one to go closes ODE.
std::shared_ptr<void> acquire_runtime();

struct WorldDeleter {
    void operator()(dxWorld *w) const { dWorldDestroy(w); }
};
struct SpaceDeleter {
    void operator()(dxSpace *s) const { dSpaceDestroy(s); }
};
struct GeomDeleter {
    void operator()(dxGeom *g) const { dGeomDestroy(g); }
};
struct BodyDeleter {
    void operator()(dxBody *b) const { dBodyDestroy(b); }
};
struct JointDeleter {
    void operator()(dxJoint *j) const { dJointDestroy(j); }
};
struct JointGroupDeleter {
    void operator()(dxJointGroup *g) const { dJointGroupDestroy(g); }
};

using WorldPtr = std::unique_ptr<dxWorld, WorldDeleter>;
using SpacePtr = std::unique_ptr<dxSpace, SpaceDeleter>;
using GeomPtr = std::unique_ptr<dxGeom, GeomDeleter>;
using BodyPtr = std::unique_ptr<dxBody, BodyDeleter>;
using JointPtr = std::unique_ptr<dxJoint, JointDeleter>;
using JointGroupPtr = std::unique_ptr<dxJointGroup, JointGroupDeleter>;

} // namespace skuba::sim::ode
