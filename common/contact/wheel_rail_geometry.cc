#include "common/contact/wheel_rail_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/util/csv_writer.h"
#include "common/util/input_error.h"

namespace tcopt::contact {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Rail table spacing (m). The table is a cubic spline of the inclined rail head; 0.02 mm keeps
// its interpolation error far below a micrometre even on the steep gauge corner.
constexpr double kRailTableStepM = 2e-5;
// Steepest rail surface (track frame) kept in the table: beyond 80° no wheel flank reaches
// (S1002's flank is 70°) and a function table would degrade towards the vertical.
const double kMaxRailSlope = std::tan(80.0 * M_PI / 180.0);
// Two local gap minima separated by a hump lower than this (m) above the higher of them are
// one contact (numerical ripples of a nearly conformal contact), not two.
constexpr double kMergeHumpM = 1e-6;
constexpr int kMaxMinima = 16;

struct GapDerivatives {
  double gap;     // g (m)
  double slope;   // dg/dS
  double second;  // d²g/dS²
  double eta;     // lateral of the wheel point in the side frame (m)
  SplineSample wheel;
  SplineSample rail;
};

}  // namespace

WheelRailGeometry::WheelRailGeometry(Profile wheel, Profile rail, ContactSetup setup)
    : wheel_(std::move(wheel)), rail_(std::move(rail)), setup_(setup) {
  setup_.validate("contact");
  half_taping_m_ = setup_.taping_line_half_spacing_m();
  r0_m_ = setup_.nominal_rolling_radius_m;
  const double t = setup_.inclination_tan();
  cos_incl_ = 1.0 / std::sqrt(1.0 + t * t);
  sin_incl_ = t * cos_incl_;

  // Rail head rotated by the inclination, about its own origin (centre line, crown): the
  // rail's up vector tilts towards the track centre (towards -u in the side frame).
  const auto rotate = [&](double yr, double zr, double* u, double* w) {
    *u = yr * cos_incl_ + zr * sin_incl_;
    *w = yr * sin_incl_ - zr * cos_incl_;
  };
  const double y_front = rail_.front_m(), y_back = rail_.back_m();
  const int n_dense = static_cast<int>(std::ceil((y_back - y_front) / 1e-5)) + 1;
  std::vector<double> du(n_dense), dw(n_dense), dslope(n_dense);
  double top_w = -kInf;
  for (int i = 0; i < n_dense; ++i) {
    const double yr = std::min(y_front + 1e-5 * i, y_back);
    const SplineSample s = rail_.sample(yr);
    rotate(yr, s.value, &du[i], &dw[i]);
    // dw/du along the curve: (sin - z' cos) / (cos + z' sin)
    dslope[i] = (sin_incl_ - s.slope * cos_incl_) / (cos_incl_ + s.slope * sin_incl_);
    if (cos_incl_ + s.slope * sin_incl_ <= 0) dslope[i] = kInf;
    top_w = std::max(top_w, dw[i]);
  }
  rail_origin_w_m_ = -top_w;  // top of rail at w = 0

  // Gauge point: the innermost point of the head no deeper than gauge_depth below the top,
  // searched from the top towards the gauge (inner, -u) side until the face passes below
  // the gauge depth; the crossing itself is interpolated between the dense samples.
  const int top_index = static_cast<int>(std::max_element(dw.begin(), dw.end()) - dw.begin());
  const double depth_w = -setup_.gauge_depth_m - rail_origin_w_m_;  // in rotated coordinates
  double gauge_u = du[top_index];
  bool reaches_depth = false;
  for (int i = top_index; i > 0; --i) {
    gauge_u = std::min(gauge_u, du[i]);
    if (dw[i - 1] < depth_w) {
      const double f = (depth_w - dw[i]) / (dw[i - 1] - dw[i]);
      gauge_u = std::min(gauge_u, du[i] + f * (du[i - 1] - du[i]));
      reaches_depth = true;
      break;
    }
  }
  if (!reaches_depth) {
    throw InputError("contact.rail", "profile '" + rail_.name() + "' does not reach " +
                                         format_number(setup_.gauge_depth_m * 1e3) +
                                         " mm below the top of rail on its gauge side, so the "
                                         "gauge point cannot be placed");
  }
  rail_origin_u_m_ = 0.5 * setup_.gauge_m - gauge_u;

  // Rail surface table w(u) over the part of the head whose track-frame slope stays within
  // kMaxRailSlope, contiguous around the top.
  int first = top_index, last = top_index;
  while (first > 0 && std::abs(dslope[first - 1]) <= kMaxRailSlope && du[first - 1] < du[first])
    --first;
  while (last + 1 < n_dense && std::abs(dslope[last + 1]) <= kMaxRailSlope &&
         du[last + 1] > du[last])
    ++last;
  const double u_lo = du[first], u_hi = du[last];
  const int n_table = static_cast<int>(std::floor((u_hi - u_lo) / kRailTableStepM)) + 1;
  if (n_table < 100)
    throw InputError("contact.rail", "profile '" + rail_.name() + "' is too narrow");
  std::vector<double> tu(n_table), tw(n_table);
  int j = first;
  for (int k = 0; k < n_table; ++k) {
    const double u = u_lo + kRailTableStepM * k;
    while (j + 1 < last && du[j + 1] < u) ++j;
    // bisection on the rail's own lateral between dense samples j and j+1
    double a = y_front + 1e-5 * j, b = std::min(y_front + 1e-5 * (j + 1), y_back);
    for (int it = 0; it < 60; ++it) {
      const double m = 0.5 * (a + b);
      double um, wm;
      rotate(m, rail_.sample(m).value, &um, &wm);
      (um < u ? a : b) = m;
    }
    double um, wm;
    const double yr = 0.5 * (a + b);
    rotate(yr, rail_.sample(yr).value, &um, &wm);
    tu[k] = rail_origin_u_m_ + u;
    tw[k] = rail_origin_w_m_ + wm;
  }
  rail_surface_ = CubicSpline(std::move(tu), std::move(tw));
  const SplineSample lo = rail_surface_.sample(rail_surface_.front());
  const SplineSample hi = rail_surface_.sample(rail_surface_.back());
  rail_lo_w_ = lo.value;
  rail_lo_slope_ = lo.slope;
  rail_hi_w_ = hi.value;
  rail_hi_slope_ = hi.slope;

  // Wheel scan points.
  const double step = setup_.wheel_scan_step_m;
  for (double s = wheel_.front_m(); s <= wheel_.back_m() + 1e-12; s += step) {
    scan_s_m_.push_back(s);
    scan_u_m_.push_back(half_taping_m_ + s);
    scan_w_m_.push_back(-(r0_m_ + wheel_.sample(s).value));
  }

  const RigidContact rest = solve_rigid(0.0, 0.0);
  rest_height_m_ = rest.vertical_m;
  rest_roll_rad_ = rest.roll_rad;
  build_seed_table();
}

void WheelRailGeometry::build_seed_table() {
  // Axle lateral ±30 mm in 0.1 mm, roll ±30 mrad in 1 mrad: beyond, queries scan.
  seed_du_ = 1e-4;
  seed_droll_ = 1e-3;
  seed_nu_ = 601;
  seed_nr_ = 61;
  seed_u0_ = -0.5 * (seed_nu_ - 1) * seed_du_;
  seed_roll0_ = -0.5 * (seed_nr_ - 1) * seed_droll_;
  seeds_.assign(static_cast<std::size_t>(seed_nu_) * seed_nr_ * kSeedsPerNode,
                std::numeric_limits<double>::quiet_NaN());
  for (int i = 0; i < seed_nu_; ++i) {
    for (int j = 0; j < seed_nr_; ++j) {
      const SidePose p =
          make_side_pose(seed_u0_ + i * seed_du_, 0.0, seed_roll0_ + j * seed_droll_);
      scan_minima(p, &seeds_[(static_cast<std::size_t>(i) * seed_nr_ + j) * kSeedsPerNode],
                  kSeedsPerNode);
    }
  }
}

WheelRailGeometry::SidePose WheelRailGeometry::side_pose(Side side,
                                                         const WheelsetPose& pose) const {
  const double w = rest_height_m_ + pose.vertical_m;
  if (side == Side::kLeft) return make_side_pose(pose.lateral_m, w, pose.roll_rad);
  return make_side_pose(-pose.lateral_m, w, -pose.roll_rad);
}

WheelRailGeometry::SidePose WheelRailGeometry::make_side_pose(double u_m, double w_m,
                                                              double roll_rad) {
  return {u_m, w_m, roll_rad, std::cos(roll_rad), std::sin(roll_rad)};
}

namespace {

// Rail surface height in the side frame; beyond the table it continues along the tangent of
// its end (on the gauge side an 80° face: steeper than any wheel flank, so a wheel point there
// always sees a gap that keeps growing, and minima at the table's edge are still found).
inline SplineSample rail_at(const CubicSpline& rail, double eta) noexcept {
  const double lo = rail.front(), hi = rail.back();
  if (eta >= lo && eta <= hi) return rail.sample(eta);
  const double edge = eta < lo ? lo : hi;
  SplineSample e = rail.sample(edge);
  e.value += e.slope * (eta - edge);
  e.second = 0.0;
  return e;
}

// Gap between the wheel point at S and the rail below it, with its S-derivatives.
inline GapDerivatives gap_at(const Profile& wheel, const CubicSpline& rail, double half_taping,
                             double r0, double u, double w, double c, double s,
                             double s_m) noexcept {
  GapDerivatives d;
  d.wheel = wheel.sample(s_m);
  const double uw = half_taping + s_m;
  const double ww = -(r0 + d.wheel.value);
  d.eta = u + c * uw - s * ww;
  const double d_eta = c + s * d.wheel.slope;
  const double d2_eta = s * d.wheel.second;
  const double zeta = w + s * uw + c * ww;
  const double d_zeta = s - c * d.wheel.slope;
  const double d2_zeta = -c * d.wheel.second;
  d.rail = rail_at(rail, d.eta);
  d.gap = zeta - d.rail.value;
  d.slope = d_zeta - d.rail.slope * d_eta;
  d.second = d2_zeta - d.rail.second * d_eta * d_eta - d.rail.slope * d2_eta;
  return d;
}

}  // namespace

double WheelRailGeometry::refine_minimum(const SidePose& p, double a, double b,
                                         double x) const noexcept {
  const double c = p.cos_roll, s = p.sin_roll;
  const double lo = a, hi = b;
  bool edge_checked = false;
  // Safeguarded Newton on dg/dS = 0 inside the bracket [a, b] of the scan minimum: a Newton
  // step below 1e-11 m ends it (the error is then of the order of its square); otherwise a
  // step leaving the bracket, or a non-convex point, bisects.
  for (int it = 0; it < 60; ++it) {
    const GapDerivatives d =
        gap_at(wheel_, rail_surface_, half_taping_m_, r0_m_, p.u_m, p.w_m, c, s, x);
    if (d.slope > 0) {
      b = x;
    } else {
      a = x;
    }
    double next = 0.5 * (a + b);
    if (d.second > 0) {
      const double step = d.slope / d.second;
      if (std::abs(step) < 1e-11) return x - step;
      if (x - step > a && x - step < b) {
        next = x - step;
      } else if (!edge_checked && (x - step >= hi || x - step <= lo)) {
        // Newton points beyond the bracket's own edge: when the gap still falls there (its
        // slope has the sign it has here), the lowest point of the bracket is that edge,
        // which is no minimum of the pose, and bisecting towards it would take ~30 steps.
        edge_checked = true;
        const double edge = x - step >= hi ? hi : lo;
        const double edge_slope =
            gap_at(wheel_, rail_surface_, half_taping_m_, r0_m_, p.u_m, p.w_m, c, s, edge).slope;
        if ((edge == hi && d.slope <= 0 && edge_slope <= 0) ||
            (edge == lo && d.slope > 0 && edge_slope > 0))
          return edge;
      }
    }
    if (b - a < 1e-11) return next;
    x = next;
  }
  return x;
}

void WheelRailGeometry::fill_point(const SidePose& p, double s_m, ContactPoint* pt) const noexcept {
  const double c = p.cos_roll, s = p.sin_roll;
  const GapDerivatives d =
      gap_at(wheel_, rail_surface_, half_taping_m_, r0_m_, p.u_m, p.w_m, c, s, s_m);
  const double fw1 = d.wheel.slope;
  const double rw1 = d.rail.slope;
  pt->gap_m = d.gap;
  pt->contact_angle_rad = std::atan(rw1);
  pt->penetration_m = d.gap < 0 ? -d.gap * std::cos(pt->contact_angle_rad) : 0.0;
  pt->rolling_radius_m = r0_m_ + d.wheel.value;
  pt->wheel_s_m = s_m;
  const double du = d.eta - rail_origin_u_m_;
  const double dw = d.rail.value - rail_origin_w_m_;
  pt->rail_lateral_m = cos_incl_ * du + sin_incl_ * dw;
  pt->track_y_m = d.eta;  // sign fixed by the caller for the right wheel
  pt->track_z_m = d.rail.value;
  const double wheel_norm = std::sqrt(1.0 + fw1 * fw1);
  const double rail_norm = std::sqrt(1.0 + rw1 * rw1);
  pt->wheel_curvature_rolling_1pm = 1.0 / (pt->rolling_radius_m * wheel_norm);
  pt->wheel_curvature_lateral_1pm = -d.wheel.second / (wheel_norm * wheel_norm * wheel_norm);
  pt->rail_curvature_rolling_1pm = 0.0;
  pt->rail_curvature_lateral_1pm = -d.rail.second / (rail_norm * rail_norm * rail_norm);
}

int WheelRailGeometry::scan_minima(const SidePose& p, double* s_out, int max_out) const noexcept {
  const double c = p.cos_roll, s = p.sin_roll;
  const double rail_lo = rail_surface_.front(), rail_hi = rail_surface_.back();
  struct Minimum {
    int index;
    double gap;
  };
  std::array<Minimum, kMaxMinima> minima{};
  int count = 0;
  double g2 = kInf, g1 = kInf;  // gaps of the two previous scan points
  double hump = -kInf;          // highest gap since the last minimum
  // Only the wheel points above the rail table (plus a margin for minima at its edges) are
  // scanned: |sin(roll)| * 0.6 m bounds the lateral shift of a wheel point by the roll.
  constexpr double kScanMarginM = 2e-3;
  const double spread = std::abs(s) * 0.6 + kScanMarginM;
  const double s_lo = (rail_lo - spread - p.u_m) / c - half_taping_m_;
  const double s_hi = (rail_hi + spread - p.u_m) / c - half_taping_m_;
  const int last = static_cast<int>(scan_s_m_.size()) - 1;
  const int i_lo =
      std::clamp(static_cast<int>((s_lo - scan_s_m_[0]) / setup_.wheel_scan_step_m), 0, last);
  const int n = std::clamp(static_cast<int>((s_hi - scan_s_m_[0]) / setup_.wheel_scan_step_m) + 2,
                           0, last + 1);
  for (int i = i_lo; i < n; ++i) {
    const double eta = p.u_m + c * scan_u_m_[i] - s * scan_w_m_[i];
    const double rail_w = eta >= rail_lo && eta <= rail_hi ? rail_surface_.value(eta)
                          : eta < rail_lo ? rail_lo_w_ + rail_lo_slope_ * (eta - rail_lo)
                                          : rail_hi_w_ + rail_hi_slope_ * (eta - rail_hi);
    const double g = p.w_m + s * scan_u_m_[i] + c * scan_w_m_[i] - rail_w;
    // Interior minimum at i-1 (both neighbours on the rail).
    if (i >= i_lo + 2 && g1 < g2 && g1 <= g) {
      const Minimum m{i - 1, g1};
      if (count > 0 && hump - std::max(m.gap, minima[count - 1].gap) < kMergeHumpM) {
        if (m.gap < minima[count - 1].gap) minima[count - 1] = m;
      } else if (count < kMaxMinima) {
        minima[count++] = m;
      } else {
        // Full (never seen on real profiles): replace the highest kept minimum if lower.
        auto worst =
            std::max_element(minima.begin(), minima.end(),
                             [](const Minimum& x, const Minimum& y) { return x.gap < y.gap; });
        if (m.gap < worst->gap) *worst = m;
      }
      hump = g1;
    }
    hump = std::max(hump, g);
    g2 = g1;
    g1 = g;
  }
  // The max_out lowest minima, refined.
  std::sort(minima.begin(), minima.begin() + count,
            [](const Minimum& x, const Minimum& y) { return x.gap < y.gap; });
  const int n_out = std::min(count, max_out);
  for (int k = 0; k < n_out; ++k) {
    const int i = minima[k].index;
    s_out[k] = refine_minimum(p, scan_s_m_[i - 1], scan_s_m_[i + 1], scan_s_m_[i]);
  }
  return n_out;
}

double WheelRailGeometry::highest_gap_between(const SidePose& p, double s_lo, double s_hi,
                                              double enough_m) const noexcept {
  const double c = p.cos_roll, sn = p.sin_roll;
  const auto gap = [&](double x) {
    return gap_at(wheel_, rail_surface_, half_taping_m_, r0_m_, p.u_m, p.w_m, c, sn, x);
  };
  const double step = setup_.wheel_scan_step_m;
  double best_x = s_lo, best = -kInf;
  for (double x = s_lo + step; x < s_hi; x += step) {
    const double g = gap(x).gap;
    if (g > enough_m) return g;
    if (g > best) {
      best = g;
      best_x = x;
    }
  }
  if (best == -kInf) {  // the points are closer than one step: refine from the midpoint
    best_x = 0.5 * (s_lo + s_hi);
  }
  // Safeguarded Newton on dg/dS = 0 for the maximum inside the samples around the best one
  // (dg/dS > 0 left of it, < 0 right of it); bisection where Newton leaves the bracket.
  double a = std::max(s_lo, best_x - step), b = std::min(s_hi, best_x + step), x = best_x;
  double highest = std::max(best, gap(x).gap);
  for (int it = 0; it < 60 && b - a > 1e-11; ++it) {
    const GapDerivatives d = gap(x);
    highest = std::max(highest, d.gap);
    if (d.slope > 0) {
      a = x;
    } else {
      b = x;
    }
    double next = 0.5 * (a + b);
    if (d.second < 0) {
      const double newton = x - d.slope / d.second;
      if (std::abs(d.slope / d.second) < 1e-11) break;
      if (newton > a && newton < b) next = newton;
    }
    x = next;
  }
  return std::max(highest, gap(x).gap);
}

void WheelRailGeometry::keep_closest(const SidePose& p, const double* s, int n, WheelContacts* out,
                                     double max_gap_m) const noexcept {
  std::array<ContactPoint, kMaxCandidates> all;
  int m = 0;
  for (int k = 0; k < n && m < kMaxCandidates; ++k) fill_point(p, s[k], &all[m++]);
  std::sort(all.begin(), all.begin() + m,
            [](const ContactPoint& a, const ContactPoint& b) { return a.gap_m < b.gap_m; });
  out->count = 0;
  out->hump_gap_m = kInf;
  for (int k = 0; k < m && out->count < kMaxContactsPerWheel; ++k) {
    if (all[k].gap_m <= max_gap_m) out->points[out->count++] = all[k];
  }
  if (out->count > 0) out->points[0].loaded_penetration_m = out->points[0].penetration_m;
  if (out->count < 2) return;
  // The hump between the two points decides whether they are two contacts (a hump more than
  // kMergeHumpM above the higher gap) and how the second shares the load. Its exact height
  // is only needed while it stays below kMergeHumpM (joined overlaps); above, any sample
  // that proves it is enough.
  ContactPoint& first = out->points[0];
  ContactPoint& second = out->points[1];
  const double g1 = first.gap_m, g2 = second.gap_m;
  const double hump = highest_gap_between(p, std::min(first.wheel_s_m, second.wheel_s_m),
                                          std::max(first.wheel_s_m, second.wheel_s_m),
                                          std::max(kMergeHumpM, g2 + kMergeHumpM));
  if (hump - g2 < kMergeHumpM) {  // a ripple, not a second contact
    out->count = 1;
    return;
  }
  out->hump_gap_m = hump;
  second.loaded_penetration_m = second.penetration_m;
  // With the effective hump h = hump - kMergeHumpM below zero the two overlaps are one region
  // and its depth below zero, -h, would be counted twice; it is shared in proportion to each
  // point's depth below the hump, d_i = h - g_i: vertical approaches d_i - h·d_i/(d1 + d2).
  // The second's share vanishes where it is born or merges into the first (h = g2, d2 = 0),
  // both are at their full penetration at h = 0, and the rule is symmetric in the two
  // points, so they can swap places as the closer one without a jump.
  const double h = hump - kMergeHumpM;
  if (h < 0.0) {
    const double d1 = h - g1, d2 = std::max(0.0, h - g2);
    const double approach1 = d1 - h * d1 / (d1 + d2), approach2 = d2 - h * d2 / (d1 + d2);
    first.loaded_penetration_m = first.penetration_m * (approach1 / -g1);
    second.loaded_penetration_m = second.penetration_m * (approach2 / -g2);
  }
}

void WheelRailGeometry::side_contacts(const SidePose& p, WheelContacts* out,
                                      double max_gap_m) const noexcept {
  const double fu = (p.u_m - seed_u0_) / seed_du_;
  const double fr = (p.roll_rad - seed_roll0_) / seed_droll_;
  if (!(fu >= 0.0 && fu < seed_nu_ - 1 && fr >= 0.0 && fr < seed_nr_ - 1)) {
    side_contacts_scan(p, out, max_gap_m);
    return;
  }
  const int i = static_cast<int>(fu), j = static_cast<int>(fr);
  std::array<double, 4 * kSeedsPerNode> seeds;
  int n = 0;
  for (int di = 0; di < 2; ++di) {
    for (int dj = 0; dj < 2; ++dj) {
      const double* node =
          &seeds_[(static_cast<std::size_t>(i + di) * seed_nr_ + (j + dj)) * kSeedsPerNode];
      for (int k = 0; k < kSeedsPerNode; ++k) {
        if (!std::isnan(node[k])) seeds[n++] = node[k];
      }
    }
  }
  std::sort(seeds.begin(), seeds.begin() + n);
  // Each seed is refined inside ±3 mm: between neighbouring nodes a minimum moves by less
  // (it can slide faster only where it is about to vanish into a neighbour, which then
  // carries its own seed). A result on the bracket's edge is no minimum of this pose.
  constexpr double kBracketM = 3e-3, kSameSeedM = 5e-4, kSameMinimumM = 1e-6;
  const double c = p.cos_roll, sn = p.sin_roll;
  std::array<double, kMaxCandidates> found;
  std::array<double, kMaxCandidates> gap;
  int m = 0;
  for (int k = 0; k < n; ++k) {
    if (k > 0 && seeds[k] - seeds[k - 1] < kSameSeedM) continue;
    const double lo = std::max(seeds[k] - kBracketM, scan_s_m_.front());
    const double hi = std::min(seeds[k] + kBracketM, scan_s_m_.back());
    const double s_min = refine_minimum(p, lo, hi, seeds[k]);
    if (s_min - lo < 1e-9 || hi - s_min < 1e-9) continue;
    bool known = false;
    for (int q = 0; q < m; ++q) known = known || std::abs(found[q] - s_min) < kSameMinimumM;
    if (known) continue;
    found[m] = s_min;
    gap[m] = gap_at(wheel_, rail_surface_, half_taping_m_, r0_m_, p.u_m, p.w_m, c, sn, s_min).gap;
    ++m;
  }
  // As in the scan: two minima with only a ripple (< kMergeHumpM) between them are one.
  std::array<int, kMaxCandidates> order;
  for (int k = 0; k < m; ++k) order[k] = k;
  std::sort(order.begin(), order.begin() + m, [&](int a, int b) { return found[a] < found[b]; });
  std::array<double, kMaxCandidates> kept;
  int n_kept = 0;
  int last = -1;
  for (int k = 0; k < m; ++k) {
    const int cur = order[k];
    if (last >= 0) {
      // highest gap between the two, sampled at the scan's spacing; stop once it is clearly
      // a separate minimum (usually at the first sample)
      const double level = std::max(gap[last], gap[cur]) + kMergeHumpM;
      bool ripple = true;
      const double step = setup_.wheel_scan_step_m;
      for (double x = found[last] + step; x < found[cur] && ripple; x += step) {
        ripple = gap_at(wheel_, rail_surface_, half_taping_m_, r0_m_, p.u_m, p.w_m, c, sn, x).gap <
                 level;
      }
      if (ripple) {
        if (gap[cur] < gap[last]) {
          kept[n_kept - 1] = found[cur];
          last = cur;
        }
        continue;
      }
    }
    kept[n_kept++] = found[cur];
    last = cur;
  }
  keep_closest(p, kept.data(), n_kept, out, max_gap_m);
}

void WheelRailGeometry::side_contacts_scan(const SidePose& p, WheelContacts* out,
                                           double max_gap_m) const noexcept {
  std::array<double, kMaxContactsPerWheel> s;
  const int n = scan_minima(p, s.data(), kMaxContactsPerWheel);
  keep_closest(p, s.data(), n, out, max_gap_m);
}

double WheelRailGeometry::lowest_gap(const SidePose& p) const noexcept {
  double s_min = 0.0;
  if (scan_minima(p, &s_min, 1) == 0) return kInf;
  const double c = p.cos_roll, sn = p.sin_roll;
  return gap_at(wheel_, rail_surface_, half_taping_m_, r0_m_, p.u_m, p.w_m, c, sn, s_min).gap;
}

void WheelRailGeometry::wheel_contacts(Side side, const WheelsetPose& pose, WheelContacts* out,
                                       double max_gap_m) const noexcept {
  side_contacts(side_pose(side, pose), out, max_gap_m);
  if (side == Side::kRight) {
    for (int k = 0; k < out->count; ++k) out->points[k].track_y_m = -out->points[k].track_y_m;
  }
}

void WheelRailGeometry::contacts_by_scan(const WheelsetPose& pose, WheelsetContacts* out,
                                         double max_gap_m) const noexcept {
  side_contacts_scan(side_pose(Side::kLeft, pose), &out->left, max_gap_m);
  side_contacts_scan(side_pose(Side::kRight, pose), &out->right, max_gap_m);
  for (int k = 0; k < out->right.count; ++k) {
    out->right.points[k].track_y_m = -out->right.points[k].track_y_m;
  }
}

void WheelRailGeometry::contacts(const WheelsetPose& pose, WheelsetContacts* out,
                                 double max_gap_m) const noexcept {
  wheel_contacts(Side::kLeft, pose, &out->left, max_gap_m);
  wheel_contacts(Side::kRight, pose, &out->right, max_gap_m);
}

RigidContact WheelRailGeometry::solve_rigid(double lateral_m, double rest_height_m) const {
  // Find the roll at which both wheels' lowest gaps (axle at height 0) are equal; then the
  // axle height that closes them. Near the physical root the residual rises with the roll (it
  // lifts the left wheel and lowers the right); far from it the wheels' own tilt can fold it
  // back, so the bracket is grown outwards from zero roll in small steps and the first sign
  // change is taken, then refined by the Illinois method.
  const auto residual = [&](double roll) {
    return lowest_gap(make_side_pose(lateral_m, 0.0, roll)) -
           lowest_gap(make_side_pose(-lateral_m, 0.0, -roll));
  };
  constexpr double kRollStep = 1e-3, kRollLimit = 0.05;
  double a = 0.0, fa = residual(0.0);
  double b = a, fb = fa;
  const double direction = fa < 0 ? 1.0 : -1.0;
  while (std::isfinite(fb) && (fb < 0) == (fa < 0) && std::abs(b) < kRollLimit) {
    a = b;
    fa = fb;
    b += direction * kRollStep;
    fb = residual(b);
  }
  if (!std::isfinite(fa) || !std::isfinite(fb) || (fb < 0) == (fa < 0)) {
    throw std::runtime_error("rigid contact: no roll within 0.05 rad balances the wheels at y = " +
                             format_number(lateral_m) + " m");
  }
  if (a > b) {
    std::swap(a, b);
    std::swap(fa, fb);
  }
  double roll = 0.0;
  int side = 0;
  for (int it = 0; it < 200; ++it) {
    roll = (a * fb - b * fa) / (fb - fa);
    const double f = residual(roll);
    if (std::abs(f) < 1e-13 || b - a < 1e-14) break;
    if (f < 0) {
      a = roll;
      fa = f;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = roll;
      fb = f;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  const double height = -0.5 * (lowest_gap(make_side_pose(lateral_m, 0.0, roll)) +
                                lowest_gap(make_side_pose(-lateral_m, 0.0, -roll)));
  RigidContact r;
  r.lateral_m = lateral_m;
  r.roll_rad = roll;
  r.vertical_m = height - rest_height_m;
  side_contacts_scan(make_side_pose(lateral_m, height, roll), &r.contacts.left, kInf);
  side_contacts_scan(make_side_pose(-lateral_m, height, -roll), &r.contacts.right, kInf);
  for (int k = 0; k < r.contacts.right.count; ++k) {
    r.contacts.right.points[k].track_y_m = -r.contacts.right.points[k].track_y_m;
  }
  const auto count = [&](const WheelContacts& w) {
    int n = 0;
    for (int k = 0; k < w.count; ++k) n += w.points[k].gap_m <= setup_.two_point_gap_tolerance_m;
    return n;
  };
  r.npoints_left = count(r.contacts.left);
  r.npoints_right = count(r.contacts.right);
  return r;
}

RigidContact WheelRailGeometry::rigid_contact(double lateral_m) const {
  return solve_rigid(lateral_m, rest_height_m_);
}

}  // namespace tcopt::contact
