#include "common/track/polynomial_transition.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "common/track/horner.h"
#include "common/util/input_error.h"

namespace tcopt::track {
namespace {

std::string show(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

// Weight of A_i in Eq. 5 (WSR): the l^(i-2) coefficient of k R, i.e. k(L) R = sum w2(i) A_i.
double wsr_weight(int i) { return static_cast<double>(i) * (i - 1); }
// Weight of A_i in Eq. 8: i(L) L / H = sum w3(i) A_i.
double tangency_weight(int i) { return static_cast<double>(i) * (i - 1) * (i - 2); }

}  // namespace

void PolynomialSpec::validate(const std::string& path) const {
  const int max_order = PolynomialTransition::kMaxOrder;
  if (order < 4 || order > max_order) {
    throw InputError(path + ".order", "must be an integer in [4, " + std::to_string(max_order) +
                                          "], got " + std::to_string(order));
  }
  if (terms.size() < 2) {
    throw InputError(path + ".terms",
                     "needs at least 2 terms (seed Sec. 3.2), got " + std::to_string(terms.size()));
  }
  if (terms.front() != order) {
    throw InputError(path + ".terms[0]", "must equal the order " + std::to_string(order) +
                                             " (the highest term defines the order), got " +
                                             std::to_string(terms.front()));
  }
  for (std::size_t j = 0; j < terms.size(); ++j) {
    const std::string name = path + ".terms[" + std::to_string(j) + "]";
    if (terms[j] < 3 || terms[j] > order) {
      throw InputError(name, "must be an exponent in [3, " + std::to_string(order) + "], got " +
                                 std::to_string(terms[j]));
    }
    if (j > 0 && terms[j] >= terms[j - 1]) {
      throw InputError(name, "terms must be strictly descending, got " + std::to_string(terms[j]) +
                                 " after " + std::to_string(terms[j - 1]));
    }
  }
  if (coefficients.size() != terms.size()) {
    throw InputError(path + ".coefficients", "needs one coefficient per term (" +
                                                 std::to_string(terms.size()) + "), got " +
                                                 std::to_string(coefficients.size()));
  }
  for (std::size_t j = 0; j < coefficients.size(); ++j) {
    require_finite(path + ".coefficients[" + std::to_string(j) + "]", coefficients[j]);
  }
  if (tangent_at_end && selected_term != 0 &&
      std::find(terms.begin(), terms.end(), selected_term) == terms.end()) {
    std::string list;
    for (int t : terms) list += (list.empty() ? "" : ", ") + std::to_string(t);
    throw InputError(path + ".selected_term", "must be one of the terms {" + list + "}, got " +
                                                  std::to_string(selected_term));
  }
  if (!tangent_at_end && selected_term != 0) {
    throw InputError(path + ".selected_term",
                     "is only used with tangent_at_end = true (Eq. 8); remove it or set "
                     "tangent_at_end");
  }
  const auto check_bounds = [&](const std::vector<double>& b, const std::string& name) {
    if (!b.empty() && b.size() != terms.size()) {
      throw InputError(path + "." + name, "needs one bound per term (" +
                                              std::to_string(terms.size()) + ") or none, got " +
                                              std::to_string(b.size()));
    }
    for (std::size_t j = 0; j < b.size(); ++j) {
      require_finite(path + "." + name + "[" + std::to_string(j) + "]", b[j]);
    }
  };
  check_bounds(lower_bounds, "lower_bounds");
  check_bounds(upper_bounds, "upper_bounds");
  if (lower_bounds.empty() != upper_bounds.empty()) {
    throw InputError(path + (lower_bounds.empty() ? ".lower_bounds" : ".upper_bounds"),
                     "bounds come in pairs: give both lower_bounds and upper_bounds");
  }
  for (std::size_t j = 0; j < lower_bounds.size(); ++j) {
    if (!(lower_bounds[j] < upper_bounds[j])) {
      throw InputError(path + ".lower_bounds[" + std::to_string(j) + "]",
                       "must be < upper_bounds[" + std::to_string(j) +
                           "] = " + show(upper_bounds[j]) + ", got " + show(lower_bounds[j]));
    }
  }
}

PolynomialTransition::PolynomialTransition(const PolynomialSpec& spec, const std::string& path)
    : order_(spec.order),
      terms_(spec.terms),
      unnormalised_(spec.coefficients),
      lower_(spec.lower_bounds),
      upper_(spec.upper_bounds),
      tangent_at_end_(spec.tangent_at_end) {
  spec.validate(path);

  if (tangent_at_end_) {
    // Eq. 8: the selected coefficient becomes minus the weighted sum of the others.
    selected_ = spec.selected_term != 0 ? spec.selected_term : terms_[1];
    double others = 0.0;
    std::size_t sel = 0;
    for (std::size_t j = 0; j < terms_.size(); ++j) {
      if (terms_[j] == selected_) {
        sel = j;
      } else {
        others += tangency_weight(terms_[j]) * unnormalised_[j];
      }
    }
    unnormalised_[sel] = -others / tangency_weight(selected_);
  }

  // Eq. 5. "Zero" is relative to the size of the terms that make it up.
  double scale = 0.0;
  for (std::size_t j = 0; j < terms_.size(); ++j) {
    wsr_ += wsr_weight(terms_[j]) * unnormalised_[j];
    scale += std::abs(wsr_weight(terms_[j]) * unnormalised_[j]);
  }
  if (!(std::abs(wsr_) > 1e-12 * scale) || !std::isfinite(wsr_)) {
    throw InputError(path + ".coefficients",
                     "WSR = sum i(i-1) A_i (seed Eq. 5) is " + show(wsr_) +
                         (tangent_at_end_ ? " after the tangency condition (Eq. 8)" : "") +
                         ": the curve cannot reach k = 1/R at l = L; change the coefficients");
  }

  // Eq. 6 and the coefficient tables of Y, g and G by power of eta.
  normalised_.resize(terms_.size());
  for (std::size_t j = 0; j < terms_.size(); ++j) {
    const int i = terms_[j];
    const double a = unnormalised_[j] / wsr_;
    normalised_[j] = a;
    y_[i] = a;
    g_[i - 2] = wsr_weight(i) * a;
    G_[i - 1] = i * a;
  }
  g_degree_ = order_ - 2;

  find_trim_pieces();
  if (!trimmed_.empty() && spec.out_of_range == OutOfRangePolicy::kReject) {
    const TrimInterval& t = trimmed_.front();
    throw InputError(path + ".coefficients",
                     "the normalised curvature leaves [0, 1/R] for l/L in [" + show(t.eta_begin) +
                         ", " + show(t.eta_end) + "] (out_of_range = reject)");
  }
}

ShapeDerivatives PolynomialTransition::raw_curvature(double eta) const {
  return horner3(g_.data(), g_degree_, eta);
}

double PolynomialTransition::lateral_polynomial(double eta) const {
  return horner(y_.data(), order_, eta);
}

bool PolynomialTransition::within_bounds() const {
  for (std::size_t j = 0; j < lower_.size(); ++j) {
    if (!(lower_[j] < normalised_[j] && normalised_[j] < upper_[j])) return false;
  }
  return true;
}

void PolynomialTransition::find_trim_pieces() {
  // Roots of g and g - 1 inside (0, 1): a sign scan fine enough for a polynomial of degree
  // <= 22 on [0, 1], refined by bisection to rounding. A root where g only touches 0 or 1
  // changes nothing and is not needed.
  constexpr int kScan = 4096;
  constexpr double kSlack = 1e-13;  // rounding noise around g(0) = 0 and g(1) = 1
  std::vector<double> roots;
  const auto f = [this](double eta, double level) {
    return horner(g_.data(), g_degree_, eta) - level;
  };
  // g at every scan point, once for both levels and with the points as the inner loop (which
  // the compiler vectorises): the same operations in the same order as horner() per point,
  // so the same bits. Building a route (every job, synthetic ones too) was dominated by this.
  std::vector<double> scan_eta(kScan + 1), scan_g(kScan + 1, g_[g_degree_]);
  for (int j = 0; j <= kScan; ++j) scan_eta[j] = static_cast<double>(j) / kScan;
  for (int k = g_degree_ - 1; k >= 0; --k) {
    const double c = g_[k];
    for (int j = 0; j <= kScan; ++j) scan_g[j] = scan_g[j] * scan_eta[j] + c;
  }
  for (double level : {0.0, 1.0}) {
    double a = 0.0;
    double fa = scan_g[0] - level;
    for (int j = 1; j <= kScan; ++j) {
      const double b = scan_eta[j];
      const double fb = scan_g[j] - level;
      const bool a_side = fa > kSlack, a_other = fa < -kSlack;
      const bool b_side = fb > kSlack, b_other = fb < -kSlack;
      if ((a_side && b_other) || (a_other && b_side)) {
        double lo = a, hi = b, flo = fa;
        for (int it = 0; it < 200 && hi - lo > 1e-16; ++it) {
          const double mid = 0.5 * (lo + hi);
          const double fm = f(mid, level);
          if ((fm > 0) == (flo > 0)) {
            lo = mid;
            flo = fm;
          } else {
            hi = mid;
          }
        }
        roots.push_back(0.5 * (lo + hi));
      }
      if (b_side || b_other) {
        a = b;
        fa = fb;
      }
    }
  }
  std::sort(roots.begin(), roots.end());
  roots.erase(std::remove_if(roots.begin(), roots.end(),
                             [](double r) { return r <= 1e-12 || r >= 1.0 - 1e-12; }),
              roots.end());

  // Pieces between consecutive roots, classified at their midpoint.
  std::vector<double> edges = {0.0};
  edges.insert(edges.end(), roots.begin(), roots.end());
  edges.push_back(1.0);
  piece_count_ = 0;
  for (std::size_t j = 0; j + 1 < edges.size(); ++j) {
    if (piece_count_ == kMaxPieces) break;  // cannot happen: a degree-22 g has <= 44 roots
    const double mid = 0.5 * (edges[j] + edges[j + 1]);
    const double gm = horner(g_.data(), g_degree_, mid);
    const PieceKind kind =
        gm < 0.0 ? PieceKind::kZero : (gm > 1.0 ? PieceKind::kOne : PieceKind::kRaw);
    if (piece_count_ > 0 && pieces_[piece_count_ - 1].kind == kind) continue;
    pieces_[piece_count_++] = Piece{edges[j], kind, 0.0};
  }
  // Trimmed-shape integral at each piece start, then the report.
  double integral = 0.0;
  for (int p = 0; p < piece_count_; ++p) {
    pieces_[p].integral_at_begin = integral;
    const double b = pieces_[p].eta_begin;
    const double e = p + 1 < piece_count_ ? pieces_[p + 1].eta_begin : 1.0;
    switch (pieces_[p].kind) {
      case PieceKind::kRaw:
        integral += horner(G_.data(), order_ - 1, e) - horner(G_.data(), order_ - 1, b);
        break;
      case PieceKind::kZero:
        trimmed_.push_back({b, e, 0.0});
        break;
      case PieceKind::kOne:
        integral += e - b;
        trimmed_.push_back({b, e, 1.0});
        break;
    }
    if (p > 0) breakpoints_[breakpoint_count_++] = b;
  }
}

const PolynomialTransition::Piece& PolynomialTransition::piece_at(double eta) const {
  int p = piece_count_ - 1;
  while (p > 0 && eta < pieces_[p].eta_begin) --p;
  return pieces_[p];
}

ShapeSample PolynomialTransition::sample(double eta) const {
  ShapeDerivatives g;
  if (piece_count_ == 1) {
    g = horner3(g_.data(), g_degree_, eta);
  } else {
    const Piece& piece = piece_at(eta);
    if (piece.kind == PieceKind::kRaw) {
      g = horner3(g_.data(), g_degree_, eta);
    } else {
      g.value = piece.kind == PieceKind::kOne ? 1.0 : 0.0;
    }
  }
  return {g, g};  // Eq. 3: the cant follows the curvature exactly.
}

double PolynomialTransition::curvature_integral(double eta) const {
  if (piece_count_ == 1) return horner(G_.data(), order_ - 1, eta);
  const Piece& piece = piece_at(eta);
  switch (piece.kind) {
    case PieceKind::kRaw:
      return piece.integral_at_begin + horner(G_.data(), order_ - 1, eta) -
             horner(G_.data(), order_ - 1, piece.eta_begin);
    case PieceKind::kZero:
      return piece.integral_at_begin;
    case PieceKind::kOne:
      return piece.integral_at_begin + (eta - piece.eta_begin);
  }
  return 0.0;
}

}  // namespace tcopt::track
