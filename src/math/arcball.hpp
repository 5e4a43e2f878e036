// Shoemake's arcball (K. Shoemake, "ARCBALL: a user interface for specifying
// three-dimensional orientation using a mouse", Graphics Interface 1992, and
// "Arcball rotation control", Graphics Gems IV, 1994): a mouse position maps to
// a point on a unit sphere drawn over the view, and a drag from p0 to p1 is the
// quaternion q = p1 p0* = [p0 . p1, p0 x p1], the rotation about p0 x p1 by
// TWICE the arc from p0 to p1. Doubling is Shoemake's choice: a drag across the
// whole ball turns a full 360 degrees, and successive drags compose without
// hysteresis (dragging back to the start undoes the rotation exactly).
//
// Map of this header:
//   ArcballCircle      the ball's outline on screen, in pixels (y down)
//   arcball_point      screen point -> unit vector in the ball's frame
//   arcball_rotation   two ball points -> Shoemake's quaternion p1 p0*
//   ball_to_world      the ball's frame (right, up, out of the screen) in world
//   arcball_world_rotation   the drag as a world-space rotation for an observer
//   snapped_to_step    a rotation's angle rounded to a multiple of a step
#pragma once

#include "math/angle.hpp"
#include "math/mat.hpp"
#include "math/pipeline.hpp"
#include "math/quat.hpp"

namespace attitude {

// The ball's outline on screen: a circle in pixels, with y growing downward as
// mouse coordinates do.
struct ArcballCircle {
    double centre_x = 0, centre_y = 0;
    double radius = 1;  // > 0
};

// The circle inscribed in a viewport of the given size at (x, y): centred,
// radius half the smaller side (Shoemake draws the ball filling the view).
ArcballCircle arcball_circle_for(double x, double y, double width, double height);

// The point on the unit sphere under the mouse, in the ball's frame: x right,
// y up, z out of the screen toward the viewer (a right-handed frame). Inside
// the circle: (x, y, sqrt(1 - x² - y²)) with x, y the offset from the centre
// over the radius; outside: the nearest point of the rim, (x, y, 0)
// normalised, as Shoemake does.
Vec3 arcball_point(const ArcballCircle& ball, double mouse_x, double mouse_y);

// Shoemake's q = p1 p0* for unit p0, p1 taken as pure quaternions:
// [p0 . p1, p0 x p1] (Eq 2.24 with the conjugate of p0). A unit quaternion for
// unit inputs; its rotation is about p0 x p1 by twice the angle between them.
// p0 == p1 gives the identity; p1 == -p0 is the half-turn-squared case, a full
// turn, which is also the identity rotation (q = [-1, 0]).
Quat arcball_rotation(Vec3 p0, Vec3 p1);

// The rotation taking the ball's frame (right, up, out of the screen) to world
// space for an observer's basis: its columns are u, v and -w (the observer's
// frame is left-handed; flipping w makes it a proper rotation, det +1).
Mat3 ball_to_world(const ViewBasis& basis);

// The drag from p0 to p1 (ball points) as a rotation of world space, for an
// arcball drawn in a view with this basis: q's axis is carried to world by
// ball_to_world. With the identity basis (u = x, v = y, w = -z) it is q itself.
Quat arcball_world_rotation(const ViewBasis& basis, Vec3 p0, Vec3 p1);

// The same rotation with its angle rounded to the nearest multiple of `step`
// about its own axis (the viewer's 15-degree snap). A rotation whose angle
// rounds to zero becomes the identity. The result is canonical (w >= 0).
Quat snapped_to_step(Quat q, Radians step);

}  // namespace attitude
