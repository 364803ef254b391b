#pragma once

#include "common/track/route.h"

namespace tcopt::track {

/// Where a transition from a straight puts the circle it leads to (docs/optimiser.md, "The
/// same alignment"). In the transition's own frame (TransitionGeometry: origin at the
/// straight's end, x along the straight into the curve, y towards the circle's side) the
/// transition ends at (x(L), y(L)) with tangent angle theta(L) on the circle of radius R,
/// whose centre therefore lies at (x(L) - R sin theta(L), y(L) + R cos theta(L)). The
/// circle is fixed by R and that centre; theta(L) says where on it the transition joins.
/// Every quantity is a magnitude, the same for a left- and a right-hand curve and for an
/// entrance and a (mirrored) exit curve.
struct CircleAlignment {
  double radius = 0.0;     ///< R, m
  double end_angle = 0.0;  ///< theta(L), rad: the transition's turn
  /// p = y(L) - R (1 - cos theta(L)), m: how far the circle lies inside the straight's
  /// prolongation (its centre is at p + R from that line).
  double shift = 0.0;
  /// x_c = x(L) - R sin theta(L), m: the station of the circle's centre along the straight,
  /// from the straight's end; there the circle runs parallel to the straight.
  double centre_station = 0.0;
};

/// The circle alignment of transition `section` of `route`, from the route's own plan
/// geometry (transition_geometry). Throws std::invalid_argument unless `section` is a
/// transition whose low-curvature end has zero curvature (a straight) and whose other end
/// has not.
CircleAlignment circle_alignment(const Route& route, int section);

}  // namespace tcopt::track
