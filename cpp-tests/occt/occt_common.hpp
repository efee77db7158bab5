// Shared helpers of the Open CASCADE cross-checks of knotwork's curve operations
// (test_occt_ops.cpp, bench_occt_ops.cpp): a plain-data spline, a random generator of such
// splines, RAII knotwork handles, a wrapper over Geom_BSplineCurve / Geom2d_BSplineCurve, and a
// markdown report of maximum errors.
//
// Conventions. A `Spline` holds the flat knot vector (n + p + 1 values), the n control points
// (dimension 2 or 3, point after point) and n weights (all 1 for a polynomial curve). Its domain
// is [u_p, u_n] in both libraries (knotwork's and Geom_BSplineCurve's FirstParameter/LastParameter
// for non-periodic curves). 2D curves go to Geom2d_BSplineCurve, 3D ones to Geom_BSplineCurve;
// points read back from OCCT are always Vec3 (z = 0 in 2D).

#ifndef KW_OCCT_COMMON_HPP
#define KW_OCCT_COMMON_HPP

#include <knotwork.h>

#include <Geom2d_BSplineCurve.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_Array1OfPnt2d.hxx>
#include <gp_Pnt.hxx>
#include <gp_Pnt2d.hxx>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace kwo {

using Vec3 = std::array<double, 3>;

inline double distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

inline std::string occt_what(const Standard_Failure& e) {
  const char* m = e.GetMessageString();
  return std::string("OCCT ") + e.DynamicType()->Name() + (m && *m ? std::string(": ") + m : std::string());
}

// ---------------------------------------------------------------------------------------------
// Random numbers

class Rng {
 public:
  explicit Rng(uint64_t seed) : gen_(seed) {}
  double real(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen_); }
  // 10^x, x uniform in [lo, hi].
  double pow10(double lo, double hi) { return std::pow(10.0, real(lo, hi)); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen_); }
  bool coin() { return integer(0, 1) == 1; }
  std::mt19937_64& engine() { return gen_; }

 private:
  std::mt19937_64 gen_;
};

// ---------------------------------------------------------------------------------------------
// Plain-data spline

struct Spline {
  int dim = 3;
  int degree = 1;
  bool rational = false;
  std::vector<double> knots;   // flat, count() + degree + 1 values
  std::vector<double> points;  // count() * dim
  std::vector<double> weights;  // count() values, all 1 when polynomial

  int count() const { return static_cast<int>(points.size()) / dim; }
  double start() const { return knots[static_cast<size_t>(degree)]; }
  double end() const { return knots[static_cast<size_t>(count())]; }
  bool clamped() const {
    const auto p = static_cast<size_t>(degree);
    return knots[0] == knots[p] && knots[knots.size() - 1] == knots[knots.size() - 1 - p];
  }
  int multiplicity(double u) const { return static_cast<int>(std::count(knots.begin(), knots.end(), u)); }
  // Distinct knot values and their multiplicities (OCCT's Knots / Multiplicities).
  void distinct(std::vector<double>& values, std::vector<int>& mults) const {
    values.clear();
    mults.clear();
    for (double k : knots) {
      if (!values.empty() && values.back() == k) {
        ++mults.back();
      } else {
        values.push_back(k);
        mults.push_back(1);
      }
    }
  }
  // Distinct knot values inside the domain, both ends included.
  std::vector<double> domain_knots() const {
    std::vector<double> v;
    for (double k : knots)
      if (k >= start() && k <= end() && (v.empty() || v.back() != k)) v.push_back(k);
    return v;
  }
  Vec3 point(int i) const {
    const size_t o = static_cast<size_t>(i * dim);
    return {points[o], points[o + 1], dim == 3 ? points[o + 2] : 0.0};
  }
  // Diagonal of the bounding box of the control points: the length scale of every geometric
  // tolerance.
  double polygon_size() const {
    double s2 = 0;
    for (int d = 0; d < dim; ++d) {
      double lo = INFINITY, hi = -INFINITY;
      for (int i = 0; i < count(); ++i) {
        lo = std::min(lo, points[static_cast<size_t>(i * dim + d)]);
        hi = std::max(hi, points[static_cast<size_t>(i * dim + d)]);
      }
      s2 += (hi - lo) * (hi - lo);
    }
    return std::sqrt(s2);
  }
  // The spline as C arrays (for reproductions).
  void dump(const char* name) const {
    std::printf("// %s: %s\n", name, describe().c_str());
    auto arr = [name](const char* what, const std::vector<double>& v) {
      std::printf("static const double %s_%s[%zu] = {", name, what, v.size());
      for (size_t i = 0; i < v.size(); ++i) std::printf("%s%.17g", i ? ", " : "", v[i]);
      std::printf("};\n");
    };
    arr("knots", knots);
    arr("points", points);
    if (rational) arr("weights", weights);
  }
  std::string describe() const {
    char buf[160];
    std::snprintf(buf, sizeof buf, "p=%d %dD %s %s n=%d domain [%.17g, %.17g]", degree, dim, rational ? "rational" : "polynomial",
                  clamped() ? "clamped" : "unclamped", count(), start(), end());
    return buf;
  }
};

// A random spline of the given kind. Knots: `count` control points (p + 2 .. p + 15), random
// non-uniform breakpoints (gaps within a factor ~30, domain length 10^[-1, 1] starting within one
// length of 0), interior multiplicities 1 (half of them) or random in 1..p; unclamped curves get
// end multiplicities in 1..p+1, not both p+1. Control points in a box of half-size 10^[-2, 2]
// centred within that half-size of the origin; weights 10^[-2, 2] (log-uniform) when rational.
inline Spline random_spline(Rng& rng, int degree, int dim, bool rational, bool clamped) {
  const int p = degree;
  for (;;) {
    Spline s;
    s.dim = dim;
    s.degree = p;
    s.rational = rational;
    const int n = p + 1 + rng.integer(1, 14);
    const int total = n + p + 1;
    int first = p + 1, last = p + 1;
    if (!clamped) {
      first = rng.integer(1, p + 1);
      last = rng.integer(1, p + 1);
      if (first == p + 1 && last == p + 1) (rng.coin() ? first : last) = rng.integer(1, p);
    }
    std::vector<int> mults{first};
    for (int left = total - first - last; left > 0;) {
      const int m = std::min(left, rng.coin() ? 1 : rng.integer(1, p));
      mults.push_back(m);
      left -= m;
    }
    mults.push_back(last);
    const double length = rng.pow10(-1.0, 1.0);
    std::vector<double> gaps(mults.size() - 1);
    double sum = 0;
    for (double& g : gaps) sum += (g = rng.pow10(-1.5, 0.0));
    double value = length * rng.real(-1.0, 1.0);
    for (size_t i = 0; i < mults.size(); ++i) {
      s.knots.insert(s.knots.end(), static_cast<size_t>(mults[i]), value);
      if (i < gaps.size()) value += gaps[i] * length / sum;
    }
    if (static_cast<int>(s.knots.size()) != total || !(s.knots[static_cast<size_t>(p)] < s.knots[static_cast<size_t>(n)])) continue;
    const double half = rng.pow10(-2.0, 2.0);
    double centre[3];
    for (double& c : centre) c = half * rng.real(-1.0, 1.0);
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < dim; ++d) s.points.push_back(centre[d] + half * rng.real(-1.0, 1.0));
    for (int i = 0; i < n; ++i) s.weights.push_back(rational ? rng.pow10(-2.0, 2.0) : 1.0);
    if (s.clamped() != clamped) continue;
    return s;
  }
}

// ---------------------------------------------------------------------------------------------
// knotwork

struct KwFree {
  void operator()(kw_nurbs_curve* c) const { kw_nurbs_curve_free(c); }
};
using KwCurve = std::unique_ptr<kw_nurbs_curve, KwFree>;

// "KW_STATUS_...: message" for a failed call.
inline std::string kw_error(kw_status s) {
  char buf[512] = {0};
  size_t needed = 0;
  std::string msg = kw_last_error_message(buf, sizeof buf, &needed) == KW_STATUS_OK ? buf : "(no message)";
  return std::string(kw_status_str(s)) + ": " + msg;
}

// Throws std::runtime_error("<what>: KW_STATUS_...: message") unless s is KW_STATUS_OK.
inline void kw_check(kw_status s, const char* what) {
  if (s != KW_STATUS_OK) throw std::runtime_error(std::string(what) + ": " + kw_error(s));
}

inline KwCurve kw_build(const Spline& s) {
  kw_nurbs_curve* c = nullptr;
  kw_check(kw_nurbs_curve_new(static_cast<size_t>(s.dim), static_cast<size_t>(s.degree), s.knots.data(), s.knots.size(), s.points.data(),
                              static_cast<size_t>(s.count()), s.rational ? s.weights.data() : nullptr, s.rational ? s.weights.size() : 0,
                              &c),
           "kw_nurbs_curve_new");
  return KwCurve(c);
}

inline Spline kw_read(const kw_nurbs_curve* c) {
  Spline s;
  size_t v = 0, needed = 0;
  bool rational = false;
  kw_check(kw_nurbs_curve_dimension(c, &v), "kw_nurbs_curve_dimension");
  s.dim = static_cast<int>(v);
  kw_check(kw_nurbs_curve_degree(c, &v), "kw_nurbs_curve_degree");
  s.degree = static_cast<int>(v);
  kw_check(kw_nurbs_curve_is_rational(c, &rational), "kw_nurbs_curve_is_rational");
  s.rational = rational;
  kw_check(kw_nurbs_curve_control_point_count(c, &v), "kw_nurbs_curve_control_point_count");
  s.points.resize(v * static_cast<size_t>(s.dim));
  s.weights.resize(v);
  s.knots.resize(v + static_cast<size_t>(s.degree) + 1);
  kw_check(kw_nurbs_curve_knots(c, s.knots.data(), s.knots.size(), &needed), "kw_nurbs_curve_knots");
  kw_check(kw_nurbs_curve_control_points(c, s.points.data(), s.points.size(), &needed), "kw_nurbs_curve_control_points");
  kw_check(kw_nurbs_curve_weights(c, s.weights.data(), s.weights.size(), &needed), "kw_nurbs_curve_weights");
  return s;
}

inline std::vector<Vec3> kw_points(const kw_nurbs_curve* c, const std::vector<double>& ts) {
  size_t dim = 0;
  kw_check(kw_nurbs_curve_dimension(c, &dim), "kw_nurbs_curve_dimension");
  std::vector<double> flat(ts.size() * dim);
  kw_check(kw_nurbs_curve_evaluate_many(c, ts.data(), ts.size(), flat.data(), flat.size()), "kw_nurbs_curve_evaluate_many");
  std::vector<Vec3> out(ts.size());
  for (size_t i = 0; i < ts.size(); ++i) out[i] = {flat[i * dim], flat[i * dim + 1], dim == 3 ? flat[i * dim + 2] : 0.0};
  return out;
}

// ---------------------------------------------------------------------------------------------
// Open CASCADE

// A Geom_BSplineCurve (3D) or Geom2d_BSplineCurve (2D). `visit(f)` calls f with the non-null
// handle, so operations with the same name in both classes are written once.
class Occt {
 public:
  Occt() = default;
  explicit Occt(Handle(Geom_BSplineCurve) c) : c3_(std::move(c)) {}
  explicit Occt(Handle(Geom2d_BSplineCurve) c) : c2_(std::move(c)) {}

  // May throw Standard_Failure.
  static Occt build(const Spline& s) {
    std::vector<double> values;
    std::vector<int> mults;
    s.distinct(values, mults);
    const int nk = static_cast<int>(values.size()), n = s.count();
    TColStd_Array1OfReal K(1, nk);
    TColStd_Array1OfInteger M(1, nk);
    for (int i = 1; i <= nk; ++i) {
      K(i) = values[static_cast<size_t>(i - 1)];
      M(i) = mults[static_cast<size_t>(i - 1)];
    }
    TColStd_Array1OfReal W(1, n);
    for (int i = 1; i <= n; ++i) W(i) = s.weights[static_cast<size_t>(i - 1)];
    if (s.dim == 2) {
      TColgp_Array1OfPnt2d P(1, n);
      for (int i = 1; i <= n; ++i) P(i) = gp_Pnt2d(s.point(i - 1)[0], s.point(i - 1)[1]);
      return Occt(s.rational ? new Geom2d_BSplineCurve(P, W, K, M, s.degree) : new Geom2d_BSplineCurve(P, K, M, s.degree));
    }
    TColgp_Array1OfPnt P(1, n);
    for (int i = 1; i <= n; ++i) {
      const Vec3 q = s.point(i - 1);
      P(i) = gp_Pnt(q[0], q[1], q[2]);
    }
    return Occt(s.rational ? new Geom_BSplineCurve(P, W, K, M, s.degree) : new Geom_BSplineCurve(P, K, M, s.degree));
  }

  bool is3d() const { return !c3_.IsNull(); }
  const Handle(Geom_BSplineCurve)& curve3d() const { return c3_; }
  const Handle(Geom2d_BSplineCurve)& curve2d() const { return c2_; }

  template <class F>
  auto visit(F&& f) const {
    return is3d() ? f(c3_) : f(c2_);
  }

  // An independent copy (OCCT's operations modify the curve in place).
  Occt copy() const {
    if (is3d()) return Occt(Handle(Geom_BSplineCurve)::DownCast(c3_->Copy()));
    return Occt(Handle(Geom2d_BSplineCurve)::DownCast(c2_->Copy()));
  }

  double first() const {
    return visit([](const auto& c) { return c->FirstParameter(); });
  }
  double last() const {
    return visit([](const auto& c) { return c->LastParameter(); });
  }

  Vec3 value(double t) const {
    if (is3d()) {
      gp_Pnt q;
      c3_->D0(t, q);
      return {q.X(), q.Y(), q.Z()};
    }
    gp_Pnt2d q;
    c2_->D0(t, q);
    return {q.X(), q.Y(), 0.0};
  }

  std::vector<Vec3> values(const std::vector<double>& ts) const {
    std::vector<Vec3> out;
    out.reserve(ts.size());
    for (double t : ts) out.push_back(value(t));
    return out;
  }

  // Flat knots, Euclidean poles and weights (1 for a polynomial curve).
  Spline read() const {
    Spline s;
    s.dim = is3d() ? 3 : 2;
    visit([&](const auto& c) {
      s.degree = c->Degree();
      s.rational = c->IsRational();
      const TColStd_Array1OfReal& flat = c->KnotSequence();
      for (int i = flat.Lower(); i <= flat.Upper(); ++i) s.knots.push_back(flat(i));
      for (int i = 1; i <= c->NbPoles(); ++i) s.weights.push_back(c->Weight(i));
      return 0;
    });
    for (int i = 1; i <= static_cast<int>(s.weights.size()); ++i) {
      if (is3d()) {
        const gp_Pnt& q = c3_->Pole(i);
        s.points.insert(s.points.end(), {q.X(), q.Y(), q.Z()});
      } else {
        const gp_Pnt2d& q = c2_->Pole(i);
        s.points.insert(s.points.end(), {q.X(), q.Y()});
      }
    }
    return s;
  }

  // 1-based index of the value u in OCCT's distinct knots, 0 if absent.
  int knot_index(double u) const {
    return visit([u](const auto& c) {
      for (int i = 1; i <= c->NbKnots(); ++i)
        if (c->Knot(i) == u) return i;
      return 0;
    });
  }

 private:
  Handle(Geom_BSplineCurve) c3_;
  Handle(Geom2d_BSplineCurve) c2_;
};

// ---------------------------------------------------------------------------------------------
// Comparisons

// Largest |a_i - b_i| over two point lists of equal length.
inline double max_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double m = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) m = std::max(m, distance(a[i], b[i]));
  return a.size() == b.size() ? m : INFINITY;
}

// Largest control-point distance and largest relative weight difference |w_a - w_b| / w_b
// (weights are positive) of two splines with the same number of control points; infinity when
// the counts differ. `which`: all control points (0), only those whose B-spline N_i (support
// [u_i, u_{i+p+1}] of a's knots) overlaps the domain (1), only the others (2): with an unclamped
// end knot of multiplicity p inside the knot vector, the control points beyond it no longer
// influence the curve over its domain and are arbitrary.
inline std::pair<double, double> max_pole_differences(const Spline& a, const Spline& b, int which = 0) {
  if (a.count() != b.count() || a.dim != b.dim) return {INFINITY, INFINITY};
  double dp = 0, dw = 0;
  for (int i = 0; i < a.count(); ++i) {
    const bool influential = a.knots[static_cast<size_t>(i + a.degree + 1)] > a.start() && a.knots[static_cast<size_t>(i)] < a.end();
    if ((which == 1 && !influential) || (which == 2 && influential)) continue;
    dp = std::max(dp, distance(a.point(i), b.point(i)));
    const double wb = b.weights[static_cast<size_t>(i)];
    dw = std::max(dw, std::fabs(a.weights[static_cast<size_t>(i)] - wb) / wb);
  }
  return {dp, dw};
}

// Largest difference of the homogeneous control points (w P, w) of the influential poles,
// relative to the largest homogeneous coordinate of `b`. Operations in homogeneous space
// (both libraries work there) make errors relative to that scale; measuring each weight or
// projected point against its own size would magnify them by up to w_max / w_min.
inline double max_homogeneous_difference(const Spline& a, const Spline& b) {
  if (a.count() != b.count() || a.dim != b.dim) return INFINITY;
  double d = 0, scale = 0;
  for (int i = 0; i < a.count(); ++i) {
    const bool influential = a.knots[static_cast<size_t>(i + a.degree + 1)] > a.start() && a.knots[static_cast<size_t>(i)] < a.end();
    if (!influential) continue;
    const double wa = a.weights[static_cast<size_t>(i)], wb = b.weights[static_cast<size_t>(i)];
    d = std::max(d, std::fabs(wa - wb));
    scale = std::max(scale, std::fabs(wb));
    for (int k = 0; k < a.dim; ++k) {
      const double ha = wa * a.points[static_cast<size_t>(i * a.dim + k)], hb = wb * b.points[static_cast<size_t>(i * b.dim + k)];
      d = std::max(d, std::fabs(ha - hb));
      scale = std::max(scale, std::fabs(hb));
    }
  }
  return scale > 0 ? d / scale : d;
}

// `count` random parameters in [a, b], the ends, and every knot value of `with` inside [a, b].
inline std::vector<double> sample_parameters(Rng& rng, double a, double b, int count, const std::vector<const Spline*>& with) {
  std::vector<double> ts{a, b};
  for (int i = 0; i < count; ++i) ts.push_back(rng.real(a, b));
  for (const Spline* s : with)
    for (double k : s->knots)
      if (k >= a && k <= b) ts.push_back(k);
  std::sort(ts.begin(), ts.end());
  ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
  return ts;
}

// ---------------------------------------------------------------------------------------------
// Report: one markdown row per (operation, comparison) with the number of cases, the largest
// error on polynomial and on rational curves, the tolerance and the number of violations.
// Exact comparisons (tolerance 0) count mismatches instead of errors.

class Report {
 public:
  struct Row {
    std::string op, what;
    double tol = 0;
    bool required = true;
    long cases = 0, violations = 0;
    long kind_cases[2] = {0, 0};  // [polynomial, rational]
    double max[2] = {0, 0};       // [polynomial, rational]
  };

  // One measurement. `err` is the relative error (or, for tol == 0, 0 = equal / 1 = differs).
  // A required row fails when err > tol (NaN fails too); an informational row only counts.
  void add(const std::string& op, const std::string& what, double tol, bool required, double err, bool rational,
           const std::string& context) {
    Row& r = row(op, what, tol, required);
    ++r.cases;
    ++r.kind_cases[rational ? 1 : 0];
    double& m = r.max[rational ? 1 : 0];
    if (std::isnan(err))
      m = err;
    else if (!std::isnan(m) && err > m)
      m = err;
    if (!(err <= tol)) {
      ++r.violations;
      if (required) {
        ++violations_;
        if (printed_++ < max_printed)
          std::printf("VIOLATION %s / %s: %.3e > %.1e\n    %s\n", op.c_str(), what.c_str(), err, tol, context.c_str());
      }
    }
  }
  void exact(const std::string& op, const std::string& what, bool equal, bool rational, const std::string& context,
             bool required = true) {
    add(op, what, 0.0, required, equal ? 0.0 : 1.0, rational, context);
  }
  void fail(const std::string& what, const std::string& context) {
    ++failures_;
    ++failure_kinds_[what];
    if (printed_++ < max_printed) std::printf("FAIL %s\n    %s\n", what.c_str(), context.c_str());
  }
  const std::map<std::string, long>& failure_kinds() const { return failure_kinds_; }
  int max_printed = 25;  // detailed messages printed for the first violations and failures
  long violations() const { return violations_; }
  long failures() const { return failures_; }

  void print() const {
    std::printf("| operation | comparison | cases | max poly | max rational | tol | violations |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|\n");
    for (const Row& r : rows_) {
      char tol[32], cell[2][32];
      if (r.tol == 0)
        std::snprintf(tol, sizeof tol, "exact%s", r.required ? "" : " (info)");
      else
        std::snprintf(tol, sizeof tol, "%.0e%s", r.tol, r.required ? "" : " (info)");
      for (int k = 0; k < 2; ++k) {
        if (r.kind_cases[k] == 0)
          std::snprintf(cell[k], sizeof cell[k], "-");
        else if (r.tol == 0)
          std::snprintf(cell[k], sizeof cell[k], "%s", r.max[k] == 0 ? "equal" : "DIFFER");
        else
          std::snprintf(cell[k], sizeof cell[k], "%.2e", r.max[k]);
      }
      const char* a = cell[0];
      const char* b = cell[1];
      std::printf("| %s | %s | %ld | %s | %s | %s | %ld%s |\n", r.op.c_str(), r.what.c_str(), r.cases, a, b, tol, r.violations,
                  r.required || r.violations == 0 ? "" : " (not required)");
    }
  }

 private:
  Row& row(const std::string& op, const std::string& what, double tol, bool required) {
    const auto key = std::make_pair(op, what);
    auto it = index_.find(key);
    if (it != index_.end()) return rows_[it->second];
    index_.emplace(key, rows_.size());
    rows_.push_back(Row{op, what, tol, required, 0, 0, {0, 0}});
    return rows_.back();
  }
  std::vector<Row> rows_;
  std::map<std::pair<std::string, std::string>, size_t> index_;
  std::map<std::string, long> failure_kinds_;
  long violations_ = 0, failures_ = 0;
  int printed_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Point sets and the command line shared by the fitting and interpolation cross-checks.

// A point set of `dim` (2 or 3) coordinates per point, point after point.
struct PointSet {
  int dim = 3;
  std::vector<double> flat;  // n * dim
  int count() const { return static_cast<int>(flat.size()) / dim; }
  Vec3 point(int i) const {
    const size_t o = static_cast<size_t>(i * dim);
    return {flat[o], flat[o + 1], dim == 3 ? flat[o + 2] : 0.0};
  }
  // Diagonal of the bounding box.
  double size() const {
    double s2 = 0;
    for (int d = 0; d < dim; ++d) {
      double lo = INFINITY, hi = -INFINITY;
      for (int i = 0; i < count(); ++i) {
        lo = std::min(lo, flat[static_cast<size_t>(i * dim + d)]);
        hi = std::max(hi, flat[static_cast<size_t>(i * dim + d)]);
      }
      s2 += (hi - lo) * (hi - lo);
    }
    return std::sqrt(s2);
  }
};

// The parameters KW_PARAM_UNIFORM, KW_PARAM_CHORD_LENGTH and KW_PARAM_CENTRIPETAL assign, as
// include/knotwork.h documents them.
inline std::vector<double> parameters(const PointSet& s, uint32_t param) {
  const int n = s.count();
  std::vector<double> t(static_cast<size_t>(n), 0.0);
  if (param == KW_PARAM_UNIFORM) {
    for (int k = 0; k < n; ++k) t[static_cast<size_t>(k)] = static_cast<double>(k) / static_cast<double>(n - 1);
    return t;
  }
  std::vector<double> cum(static_cast<size_t>(n), 0.0);
  for (int k = 1; k < n; ++k) {
    double d = distance(s.point(k - 1), s.point(k));
    if (param == KW_PARAM_CENTRIPETAL) d = std::sqrt(d);
    cum[static_cast<size_t>(k)] = cum[static_cast<size_t>(k - 1)] + d;
  }
  const double total = cum[static_cast<size_t>(n - 1)];
  for (int k = 1; k < n - 1; ++k) t[static_cast<size_t>(k)] = cum[static_cast<size_t>(k)] / total;
  t[static_cast<size_t>(n - 1)] = 1.0;
  return t;
}

// Reads the optional arguments `[sets >= 1] [seed]` over the defaults; false (after printing
// the usage) when `sets` is not positive.
inline bool parse_sets_seed(int argc, char** argv, long& sets, uint64_t& seed) {
  if (argc > 1) sets = std::strtol(argv[1], nullptr, 10);
  if (argc > 2) seed = std::strtoull(argv[2], nullptr, 10);
  if (sets < 1) {
    std::fprintf(stderr, "usage: %s [sets >= 1] [seed]\n", argv[0]);
    return false;
  }
  return true;
}

}  // namespace kwo

#endif  // KW_OCCT_COMMON_HPP
