// Exact (continuous) defuzzification of Mamdani outputs: DefuzzMode::exact.
#include <algorithm>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <limits>
#include <span>
#include <vector>

#include "ridelab/fuzzy/detail/engine_core.hpp"
#include "ridelab/hash.hpp"

namespace ridelab::fuzzy {

using detail::EngineCore;
namespace {

// Value at y of the piecewise-linear function through `k[0..n)`, constant outside.
// Evaluated on the segment that contains `probe`, so that a jump (two knots with the same x)
// is resolved the way the caller asks: the line valid around `probe`.
double pl_value(const Knot* k, std::size_t n, double y, double probe) noexcept {
  if (probe <= k[0].x) return k[0].y;
  if (probe >= k[n - 1].x) return k[n - 1].y;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (probe >= k[i].x && probe <= k[i + 1].x && k[i + 1].x > k[i].x)
      return k[i].y + (k[i + 1].y - k[i].y) * (y - k[i].x) / (k[i + 1].x - k[i].x);
  }
  return k[n - 1].y;
}

struct Integrals {
  double area = 0.0;
  double moment = 0.0;
};

void add_piece(const Piece& p, double& area, double& moment) noexcept {
  const double len = p.b - p.a;
  area += 0.5 * (p.ya + p.yb) * len;
  moment += len * (p.a * (2 * p.ya + p.yb) + p.b * (p.ya + 2 * p.yb)) / 6.0;
}
void add_piece(const Piece& p, Integrals& in) noexcept {
  add_piece(p, in.area, in.moment);
}

// Within a linear piece, the t in [0, len] where the area from a reaches r.
double solve_in_piece(const Piece& p, double r) noexcept {
  const double len = p.b - p.a;
  const double s = (p.yb - p.ya) / len;
  const double disc = std::max(0.0, p.ya * p.ya + 2 * s * r);
  const double denom = p.ya + std::sqrt(disc);
  if (denom <= 0) return p.a;
  return p.a + std::clamp(2 * r / denom, 0.0, len);
}

// Two doubles in one register (GCC and Clang vector extensions: SSE2 on x86-64, NEON on arm64).
using Pair = double __attribute__((vector_size(16)));
inline Pair load_pair(const double p[2]) noexcept {
  Pair v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// max(h, 0) without a branch (GCC turns std::max into one here, and this one is unpredictable)
inline double max0(double h) noexcept {
#if defined(__SSE2__)
  return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(h), _mm_setzero_pd()));
#else
  return h > 0.0 ? h : 0.0;
#endif
}

// The line of segment g at y (g.ya, g.yb exactly at its ends).
inline double line_at(const Piece& g, double y) noexcept {
  if (y == g.a || g.b == g.a) return g.ya;
  if (y == g.b) return g.yb;
  return g.ya + (g.yb - g.ya) * (y - g.a) / (g.b - g.a);
}

// int over [a, b] of min(w, the line from ya to yb), and its moment, added to area and moment.
inline void add_clipped(double a, double b, double ya, double yb, double w, double& area,
                        double& moment) noexcept {
  if (!(b > a)) return;
  if (ya <= w && yb <= w) {
    add_piece(Piece{a, b, ya, yb}, area, moment);
  } else if (ya >= w && yb >= w) {
    add_piece(Piece{a, b, w, w}, area, moment);
  } else {
    const double c = a + (b - a) * (w - ya) / (yb - ya);
    add_piece(Piece{a, c, std::min(ya, w), w}, area, moment);
    add_piece(Piece{c, b, w, std::min(yb, w)}, area, moment);
  }
}

// min(f, g) of two piecewise-linear functions given as segments over their supports, as
// segments over the common support (split where the lines cross).
std::vector<Piece> min_of(std::span<const Piece> f, std::span<const Piece> g) {
  std::vector<Piece> out;
  if (f.empty() || g.empty()) return out;
  std::size_t i = 0, k = 0;
  double p = std::max(f.front().a, g.front().a);
  const double end = std::min(f.back().b, g.back().b);
  while (i < f.size() && f[i].b <= p)
    ++i;
  while (k < g.size() && g[k].b <= p)
    ++k;
  while (p < end && i < f.size() && k < g.size()) {
    const Piece& gs = f[i];
    const Piece& gt = g[k];
    const double q = std::min({gs.b, gt.b, end});
    if (q > p) {
      const double s0 = line_at(gs, p), s1 = line_at(gs, q);
      const double t0 = line_at(gt, p), t1 = line_at(gt, q);
      const double d0 = s0 - t0, d1 = s1 - t1;
      if ((d0 < 0 && d1 > 0) || (d0 > 0 && d1 < 0)) {  // the lines cross inside
        const double c = p + (q - p) * d0 / (d0 - d1);
        const double vc = s0 + (s1 - s0) * (c - p) / (q - p);
        out.push_back({p, c, std::min(s0, t0), vc});
        out.push_back({c, q, vc, std::min(s1, t1)});
      } else {
        out.push_back({p, q, std::min(s0, t0), std::min(s1, t1)});
      }
    }
    p = q;
    if (gs.b <= p) ++i;
    if (gt.b <= p) ++k;
  }
  return out;
}

// A(w) = int min(w, f) and M(w) = int (y - ref) min(w, f) over the pieces of f.
void clipped_integrals(std::span<const Piece> f, double w, double ref, double& area,
                       double& moment) noexcept {
  area = moment = 0;
  for (const Piece& g : f)
    add_clipped(g.a - ref, g.b - ref, g.ya, g.yb, w, area, moment);
}

}  // namespace

void EngineCore::plan_segments(std::size_t j) {
  auto& plan = outputs_[j];
  const auto& var = fis_.outputs()[j];
  const double lo = var.min, hi = var.max;
  plan.segment_begin.assign(1, 0);
  for (const Slot& sl : plan.slots) {
    const Term& t = var.terms[static_cast<std::size_t>(sl.term)];
    Knot k[4];
    const std::size_t n = piecewise_linear_knots(t.shape, t.params, k);
    if (sl.negated)
      for (std::size_t i = 0; i < n; ++i)
        k[i].y = 1.0 - k[i].y;
    double xs[6];
    std::size_t m = 0;
    xs[m++] = lo;
    for (std::size_t i = 0; i < n; ++i)
      if (k[i].x > lo && k[i].x < hi && k[i].x > xs[m - 1]) xs[m++] = k[i].x;
    xs[m++] = hi;
    const std::size_t first = plan.segments.size();
    for (std::size_t i = 0; i + 1 < m; ++i) {
      const double a = xs[i], b = xs[i + 1], mid = 0.5 * (a + b);
      const Piece g{a, b, pl_value(k, n, a, mid), pl_value(k, n, b, mid)};
      // only the support: no zero segments before it, none after it
      if (plan.segments.size() == first && g.ya == 0 && g.yb == 0) continue;
      plan.segments.push_back(g);
    }
    while (plan.segments.size() > first && plan.segments.back().ya == 0 &&
           plan.segments.back().yb == 0)
      plan.segments.pop_back();
    plan.segment_begin.push_back(static_cast<std::uint32_t>(plan.segments.size()));
  }
  // pairwise: every elementary interval between segment ends lies in at most two supports
  plan.pairwise = false;
  if (fis_.implication() != Op::min || fis_.aggregation() != Op::max ||
      fis_.defuzz() != Defuzz::centroid)
    return;
  const std::size_t n = plan.slots.size();
  std::vector<double> ends, sa(n), sb(n);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;  // slots whose supports overlap
  for (std::size_t s = 0; s < n; ++s) {
    const auto b = plan.segment_begin[s], e = plan.segment_begin[s + 1];
    if (b == e) {
      sa[s] = sb[s] = lo;  // empty support
      continue;
    }
    sa[s] = plan.segments[b].a;
    sb[s] = plan.segments[e - 1].b;
    ends.push_back(sa[s]);
    ends.push_back(sb[s]);
  }
  std::sort(ends.begin(), ends.end());
  for (std::size_t i = 0; i + 1 < ends.size(); ++i) {
    const double m = 0.5 * (ends[i] + ends[i + 1]);
    if (!(ends[i + 1] > ends[i])) continue;
    int covering = 0;
    for (std::size_t s = 0; s < n; ++s)
      covering += sa[s] < m && m < sb[s];
    if (covering > 2) return;
  }
  for (std::size_t s = 0; s < n; ++s)
    for (std::size_t t = s + 1; t < n; ++t)
      if (sa[s] < sb[t] && sa[t] < sb[s])
        pairs.emplace_back(static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(t));
  plan.pairwise = true;
  plan.moment_ref = 0.5 * (lo + hi);
  plan.clip_terms.clear();
  plan.clip_begin.assign(1, 0);
  auto segments = [&](std::uint32_t k) {
    return std::span(plan.segments.data() + plan.segment_begin[k],
                     plan.segments.data() + plan.segment_begin[k + 1]);
  };
  for (std::uint32_t s = 0; s < n; ++s) {  // each slot's terms, then those of its pairs (s, t)
    add_clip_terms(segments(s), plan.moment_ref, 1.0, s, s, plan.clip_terms);
    for (const auto& [s1, t] : pairs)
      if (s1 == s)
        add_clip_terms(min_of(segments(s), segments(t)), plan.moment_ref, -1.0, s, t,
                       plan.clip_terms);
    plan.clip_begin.push_back(static_cast<std::uint32_t>(plan.clip_terms.size()));
  }
  plan.clip_from_zero = std::all_of(plan.clip_terms.begin(), plan.clip_terms.end(),
                                    [](const ClipTerm& c) { return c.h0 == 0; });
}

// Each P_k from the values of A and M at four evenly spaced heights of its interval (exact for
// degree 3: Newton's forward differences), less their values at h_k.
void EngineCore::add_clip_terms(std::span<const Piece> f, double ref, double sign, std::uint32_t i,
                                std::uint32_t j, std::vector<ClipTerm>& out) {
  std::vector<double> h{0.0};
  for (const Piece& g : f)
    for (const double y : {g.ya, g.yb})
      if (y > 0) h.push_back(y);
  std::sort(h.begin(), h.end());
  h.erase(std::unique(h.begin(), h.end()), h.end());
  // in s = (w - h_k) / d: p(s) = D1 s + D2 s(s-1)/2 + D3 s(s-1)(s-2)/6
  auto power = [](const double v[4], double e[4]) {
    const double d1 = v[1] - v[0], d2 = v[2] - 2 * v[1] + v[0];
    const double d3 = v[3] - 3 * v[2] + 3 * v[1] - v[0];
    e[1] = d1 - d2 / 2 + d3 / 3;
    e[2] = d2 / 2 - d3 / 2;
    e[3] = d3 / 6;
  };
  for (std::size_t k = 0; k + 1 < h.size(); ++k) {
    const double width = h[k + 1] - h[k], d = width / 3;
    double av[4], mv[4], ea[4], em[4];
    for (int q = 0; q < 4; ++q)
      clipped_integrals(f, q == 3 ? h[k + 1] : h[k] + q * d, ref, av[q], mv[q]);
    power(av, ea);
    power(mv, em);
    out.push_back(ClipTerm{i,
                           j,
                           h[k],
                           width,
                           1 / d,
                           {{sign * ea[1], sign * em[1]},
                            {sign * ea[2], sign * em[2]},
                            {sign * ea[3], sign * em[3]}}});
  }
}

bool EngineCore::pairwise_centroid(std::size_t j, Workspace& ws, double& area,
                                   double& moment) const {
  const auto& plan = outputs_[j];
  fold_onto_slots(plan, ws);
  const double* w = ws.slot_w_.data();
  if (ws.active_n_ == 0) return false;
  // Only the active slots, each with the pairs it opens: a pair whose other slot is inactive, or
  // a term whose clipping height is at or below its interval, adds exactly 0 (no branches on
  // which sets are active: they change from call to call).
  Pair sum = {0.0, 0.0};  // {area, moment}
  const ClipTerm* c = plan.clip_terms.data();
  auto add = [&]<bool from_zero>() {
    for (std::size_t a = 0; a < ws.active_n_; ++a) {
      const std::uint32_t sl = ws.active_[a];
      for (std::uint32_t k = plan.clip_begin[sl]; k < plan.clip_begin[sl + 1]; ++k) {
        const double h = std::min(w[c[k].i], w[c[k].j]);  // >= 0
        const double u = std::min(from_zero ? h : max0(h - c[k].h0), c[k].width);
        const Pair s = {u * c[k].inv_d, u * c[k].inv_d};
        sum += s * (load_pair(c[k].c[0]) + s * (load_pair(c[k].c[1]) + s * load_pair(c[k].c[2])));
      }
    }
  };
  if (plan.clip_from_zero)  // every term's interval starts at 0 (one interval per function)
    add.template operator()<true>();
  else
    add.template operator()<false>();
  area = sum[0];
  moment = sum[1];  // about plan.moment_ref
  return true;
}

bool EngineCore::max_envelope(std::size_t j, Workspace& ws, double& area, double& moment) const {
  const auto& plan = outputs_[j];
  const double lo = fis_.outputs()[j].min, hi = fis_.outputs()[j].max;
  const bool clip = fis_.implication() == Op::min;
  double tot_area = 0.0, tot_moment = 0.0;
  fold_onto_slots(plan, ws);
  auto& segs = ws.implied_;
  auto& begin = ws.set_begin_;
  segs.clear();
  begin.clear();
  for (std::size_t s = 0; s < plan.slots.size(); ++s) {
    const double w = ws.slot_w_[s];
    if (!(w > 0)) continue;
    begin.push_back(static_cast<std::uint32_t>(segs.size()));
    for (std::uint32_t g = plan.segment_begin[s]; g < plan.segment_begin[s + 1]; ++g) {
      const Piece& sg = plan.segments[g];
      if (!clip) {
        segs.push_back(Piece{sg.a, sg.b, w * sg.ya, w * sg.yb});
      } else if (sg.ya <= w && sg.yb <= w) {
        segs.push_back(sg);
      } else if (sg.ya >= w && sg.yb >= w) {
        segs.push_back(Piece{sg.a, sg.b, w, w});
      } else {  // the segment crosses the clip level once
        const double c = sg.a + (sg.b - sg.a) * (w - sg.ya) / (sg.yb - sg.ya);
        segs.push_back(Piece{sg.a, c, std::min(sg.ya, w), w});
        segs.push_back(Piece{c, sg.b, w, std::min(sg.yb, w)});
      }
    }
  }
  const std::size_t k = begin.size();
  if (k == 0) return false;
  begin.push_back(static_cast<std::uint32_t>(segs.size()));
  auto& cur = ws.cursor_;
  cur.assign(begin.begin(), begin.end() - 1);
  auto& va = ws.line_a_;
  auto& vb = ws.line_b_;
  va.resize(k);
  vb.resize(k);
  auto emit = [&](double a, double b, double ya, double yb) {
    if (!(b > a)) return;
    const Piece pc{a, b, ya, yb};
    add_piece(pc, tot_area, tot_moment);  // locals: no store per piece
    ws.pieces_.push_back(pc);
  };
  // Each set is its segments over its support and zero elsewhere. The sweep visits every
  // boundary of every set in order and skips the stretches where all sets are zero.
  constexpr double inf = std::numeric_limits<double>::infinity();
  double p = lo;
  while (p < hi) {
    double q = inf;
    for (std::size_t s = 0; s < k; ++s) {
      if (cur[s] == begin[s + 1]) continue;
      const Piece& g = segs[cur[s]];
      q = std::min(q, p < g.a ? g.a : g.b);
    }
    if (q == inf) break;
    if (q > p) {
      // On [p, q] every set is one line; the envelope of lines is convex: take the line on top
      // at p; where another is on top at q, split at their crossing, recursively if a third
      // line is above the crossing.
      std::size_t live = 0;  // the sets not zero on [p, q], compacted to the front
      for (std::size_t s = 0; s < k; ++s) {
        if (cur[s] == begin[s + 1] || segs[cur[s]].a > p) continue;
        const double ya = line_at(segs[cur[s]], p), yb = line_at(segs[cur[s]], q);
        if (ya > 0 || yb > 0) {
          va[live] = ya;
          vb[live] = yb;
          ++live;
        }
      }
      if (live == 0) {
        // nothing here
      } else if (live == 1) {
        emit(p, q, va[0], vb[0]);
      } else if (live == 2) {
        const std::size_t s = va[0] > va[1] || (va[0] == va[1] && vb[0] >= vb[1]) ? 0 : 1;
        const std::size_t t = 1 - s;
        if (vb[s] >= vb[t]) {
          emit(p, q, va[s], vb[s]);
        } else {  // s on top at p, t at q: split at the crossing
          const double da = va[s] - va[t], db = vb[s] - vb[t];
          const double c = std::clamp(p + (q - p) * da / (da - db), p, q);
          const double vc = c == p ? va[s] : va[s] + (vb[s] - va[s]) * (c - p) / (q - p);
          emit(p, c, va[s], vc);
          emit(c, q, vc, vb[t]);
        }
      } else {
        const double P = p, L = q - p;
        auto line = [&](std::size_t s, double y) {
          return y == P ? va[s] : (y == q ? vb[s] : va[s] + (vb[s] - va[s]) * (y - P) / L);
        };
        auto top = [&](double y, bool right) {  // the line on top at y; ties by slope
          std::size_t best = 0;
          for (std::size_t s = 1; s < live; ++s) {
            const double d = line(s, y) - line(best, y);
            const double slope = (vb[s] - va[s]) - (vb[best] - va[best]);
            if (d > 0 || (d == 0 && (right ? slope < 0 : slope > 0))) best = s;
          }
          return best;
        };
        auto envelope = [&](auto& self, double a, double b, int depth) -> void {
          const std::size_t s = top(a, false), t = top(b, true);
          const double sa = line(s, a), sb = line(s, b), tb = line(t, b);
          if (s == t || sb >= tb || depth > 16) {
            emit(a, b, sa, std::max(sb, tb));
            return;
          }
          const double da = sa - line(t, a), db = sb - tb;  // da >= 0 > db
          const double c = std::clamp(a + (b - a) * da / (da - db), a, b);
          const double vc = line(s, c);
          double mc = vc;
          for (std::size_t u = 0; u < live; ++u)
            mc = std::max(mc, line(u, c));
          if (mc <= vc + 1e-15 * std::fabs(vc)) {
            emit(a, c, sa, vc);
            emit(c, b, line(t, c), tb);
          } else {
            self(self, a, c, depth + 1);
            self(self, c, b, depth + 1);
          }
        };
        envelope(envelope, p, q, 0);
      }
    }
    for (std::size_t s = 0; s < k; ++s)
      while (cur[s] < begin[s + 1] && segs[cur[s]].b <= q)
        ++cur[s];
    p = q;
  }
  area = tot_area;
  moment = tot_moment;
  return true;
}

double EngineCore::mamdani_exact(std::size_t j, Workspace& ws, Status& st) const {
  ws.pieces_.clear();
  return outputs_[j].analytic ? exact_analytic(j, ws, st) : exact_quadrature(j, ws, st);
}

double EngineCore::exact_analytic(std::size_t j, Workspace& ws, Status& st) const {
  const auto& var = fis_.outputs()[j];
  const double lo = var.min, hi = var.max;
  const Op agg = fis_.aggregation();

  Integrals tot;
  if (outputs_[j].pairwise) {  // centroid, min, max: the closed form, no pieces
    ws.pieces_.clear();
    if (!pairwise_centroid(j, ws, tot.area, tot.moment) || !(tot.area > 0)) {
      st = Status::no_rule_fired;
      return (lo + hi) / 2;
    }
    return outputs_[j].moment_ref + tot.moment / tot.area;
  }
  if (agg == Op::max) {
    if (!max_envelope(j, ws, tot.area, tot.moment)) {
      st = Status::no_rule_fired;
      return (lo + hi) / 2;
    }
  } else {
    sum_of_sets(j, ws, tot.area, tot.moment);
    if (ws.sets_.empty()) {
      st = Status::no_rule_fired;
      return (lo + hi) / 2;
    }
  }
  return defuzz_pieces(ws, lo, hi, tot.area, tot.moment, st);
}

void EngineCore::sum_of_sets(std::size_t j, Workspace& ws, double& area, double& moment) const {
  const auto& plan = outputs_[j];
  const auto& var = fis_.outputs()[j];
  const double lo = var.min, hi = var.max;
  const Op agg = fis_.aggregation();
  const bool clip = fis_.implication() == Op::min;
  auto& sets = ws.sets_;
  sets.clear();
  for (std::size_t r = 0; r < plan.rule_slot.size(); ++r)
    if (plan.rule_slot[r] >= 0 && ws.strengths_[r] > 0)
      sets.emplace_back(plan.rule_slot[r], ws.strengths_[r]);
  if (sets.empty()) return;

  // Knots of every contributing set: between consecutive breaks every set is linear.
  Knot knots[64][4];
  std::size_t nk[64];
  const bool use_stack = sets.size() <= 64;
  auto knots_of = [&](std::size_t s, Knot* k) {
    const Slot& sl = plan.slots[static_cast<std::size_t>(sets[s].first)];
    const Term& t = var.terms[static_cast<std::size_t>(sl.term)];
    const std::size_t n = piecewise_linear_knots(t.shape, t.params, k);
    if (sl.negated)
      for (std::size_t i = 0; i < n; ++i)
        k[i].y = 1.0 - k[i].y;
    return n;
  };
  auto& br = ws.breaks_;
  br.clear();
  br.push_back(lo);
  br.push_back(hi);
  for (std::size_t s = 0; s < sets.size(); ++s) {
    Knot tmp[4];
    Knot* k = use_stack ? knots[s] : tmp;
    const std::size_t n = knots_of(s, k);
    if (use_stack) nk[s] = n;
    for (std::size_t i = 0; i < n; ++i)
      if (k[i].x > lo && k[i].x < hi) br.push_back(k[i].x);
  }
  std::sort(br.begin(), br.end());
  br.erase(std::unique(br.begin(), br.end()), br.end());

  auto& la = ws.line_a_;
  auto& lb = ws.line_b_;
  auto& cuts = ws.cuts_;
  Integrals tot;  // added to area and moment at the end
  for (std::size_t iv = 0; iv + 1 < br.size(); ++iv) {
    const double p = br[iv], q = br[iv + 1];
    if (!(q > p)) continue;
    const double m = 0.5 * (p + q);
    la.clear();
    lb.clear();
    for (std::size_t s = 0; s < sets.size(); ++s) {
      Knot tmp[4];
      const Knot* k = knots[s];
      std::size_t n = 0;
      if (use_stack) {
        n = nk[s];
      } else {
        n = knots_of(s, tmp);
        k = tmp;
      }
      double vp = pl_value(k, n, p, m), vq = pl_value(k, n, q, m);
      const double w = sets[s].second;
      if (!clip) {
        vp *= w;
        vq *= w;
      }
      la.push_back(vp);
      lb.push_back(vq);
    }
    // Where the aggregate may change its linear formula: clip points and crossings.
    cuts.clear();
    cuts.push_back(p);
    cuts.push_back(q);
    const double len = q - p;
    auto cross = [&](double a0, double b0, double a1, double b1) {
      const double d0 = a0 - a1, d1 = b0 - b1;
      if ((d0 < 0 && d1 > 0) || (d0 > 0 && d1 < 0)) cuts.push_back(p + len * d0 / (d0 - d1));
    };
    const std::size_t k = sets.size();
    for (std::size_t s = 0; s < k; ++s) {
      if (la[s] == 0 && lb[s] == 0) continue;
      const double ws_ = sets[s].second;
      if (clip) cross(la[s], lb[s], ws_, ws_);
      if (agg != Op::max) continue;
      for (std::size_t t = s + 1; t < k; ++t) {
        if (la[t] == 0 && lb[t] == 0) continue;
        const double wt = sets[t].second;
        cross(la[s], lb[s], la[t], lb[t]);
        if (clip) {
          cross(la[s], lb[s], wt, wt);
          cross(ws_, ws_, la[t], lb[t]);
        }
      }
    }
    std::sort(cuts.begin(), cuts.end());
    auto value_at = [&](double y) {
      const double u = (y - p) / len;
      double acc = 0.0;
      for (std::size_t s = 0; s < k; ++s) {
        double v = la[s] + (lb[s] - la[s]) * u;
        if (clip) v = std::min(v, sets[s].second);
        acc = agg == Op::max ? std::max(acc, v) : acc + v;
      }
      return acc;
    };
    for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
      const double a = cuts[c], b = cuts[c + 1];
      if (!(b > a)) continue;
      double fa = value_at(a), fb = value_at(b);
      if (agg == Op::bounded_sum && ((fa - 1) * (fb - 1) < 0)) {
        const double y1 = a + (b - a) * (1 - fa) / (fb - fa);
        Piece p1{a, y1, std::min(fa, 1.0), 1.0}, p2{y1, b, 1.0, std::min(fb, 1.0)};
        add_piece(p1, tot);
        add_piece(p2, tot);
        ws.pieces_.push_back(p1);
        ws.pieces_.push_back(p2);
        continue;
      }
      if (agg == Op::bounded_sum) {
        fa = std::min(fa, 1.0);
        fb = std::min(fb, 1.0);
      }
      const Piece pc{a, b, fa, fb};
      add_piece(pc, tot);
      ws.pieces_.push_back(pc);
    }
  }
  area += tot.area;
  moment += tot.moment;
}

double EngineCore::defuzz_pieces(Workspace& ws, double lo, double hi, double area, double moment,
                                 Status& st) const {
  if (!(area > 0)) {
    st = Status::no_rule_fired;
    return (lo + hi) / 2;
  }
  const Integrals tot{area, moment};
  const auto& pieces = ws.pieces_;
  switch (fis_.defuzz()) {
    case Defuzz::centroid:
      return tot.moment / tot.area;
    case Defuzz::bisector: {
      const double half = tot.area / 2;
      double acc = 0.0;
      for (const Piece& pc : pieces) {
        const double a = 0.5 * (pc.ya + pc.yb) * (pc.b - pc.a);
        if (acc + a >= half && a > 0) return solve_in_piece(pc, half - acc);
        acc += a;
      }
      return hi;
    }
    case Defuzz::mom:
    case Defuzz::som:
    case Defuzz::lom: {
      double top = 0.0;
      for (const Piece& pc : pieces)
        top = std::max({top, pc.ya, pc.yb});
      const double tol = top * 1e-12;
      double len_sum = 0.0, mid_sum = 0.0, pt_sum = 0.0, pt_count = 0.0;
      double last_pt = -std::numeric_limits<double>::infinity();
      double best = 0.0;
      bool have = false;
      const bool som = fis_.defuzz() == Defuzz::som;
      auto consider = [&](double y) {
        const bool better =
            !have || (som ? std::fabs(y) < std::fabs(best) : std::fabs(y) > std::fabs(best));
        if (better) best = y;
        have = true;
      };
      for (const Piece& pc : pieces) {
        const bool at_a = pc.ya >= top - tol, at_b = pc.yb >= top - tol;
        if (at_a && at_b) {
          len_sum += pc.b - pc.a;
          mid_sum += 0.5 * (pc.a + pc.b) * (pc.b - pc.a);
          if (pc.a <= 0 && pc.b >= 0) consider(0.0);
          consider(pc.a);
          consider(pc.b);
        } else {
          for (const double y : {at_a ? pc.a : NAN, at_b ? pc.b : NAN}) {
            if (std::isnan(y)) continue;
            consider(y);
            if (y > last_pt) {
              pt_sum += y;
              pt_count += 1;
              last_pt = y;
            }
          }
        }
      }
      if (fis_.defuzz() == Defuzz::mom) return len_sum > 0 ? mid_sum / len_sum : pt_sum / pt_count;
      return best;
    }
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

// Smooth output sets, hedges and Octave's operators: the aggregated set is integrated by adaptive
// Gauss-Kronrod quadrature (Boost.Math) on pieces where it is smooth. The kinks (where a clip
// starts or stops, where another rule takes over the maximum) are located first: the "branch
// signature" of the set is sampled on a grid and each change is bisected to 1e-15 of its cell.
// Quadrature then meets its tolerance quickly on every piece, and the cost stays bounded.
double EngineCore::exact_quadrature(std::size_t j, Workspace& ws, Status& st) const {
  using Quad = boost::math::quadrature::gauss_kronrod<double, 31>;
  constexpr unsigned kDepth = 14;
  constexpr double kTol = 1e-11;
  constexpr int kGrid = 64;
  const auto& plan = outputs_[j];
  const auto& var = fis_.outputs()[j];
  const double lo = var.min, hi = var.max;
  bool any = false;
  for (std::size_t r = 0; r < plan.rule_slot.size(); ++r)
    any = any || (plan.rule_slot[r] >= 0 && ws.strengths_[r] != 0);
  if (!any) {
    st = Status::no_rule_fired;
    return (lo + hi) / 2;
  }
  const Op imp = fis_.implication();
  const bool max_agg = fis_.aggregation() == Op::max;
  const bool drastic = imp == Op::drastic_product || fis_.aggregation() == Op::drastic_sum;
  // Which branch of its definition the aggregated set follows at y (hashed).
  auto signature = [&](double y) {
    Fnv1a64 h(Fnv1a64::kLegacyBasis);
    double best = -1;
    std::uint64_t arg = 0;
    for (std::size_t r = 0; r < plan.rule_slot.size(); ++r) {
      const double w = ws.strengths_[r];
      const int s = plan.rule_slot[r];
      if (w == 0 || s < 0) continue;
      const double mu = slot_membership(plan, s, j, y);
      std::uint64_t bits = 0;
      if (imp == Op::min) bits |= mu >= w ? 1u : 0u;
      if (drastic) bits |= (mu == 1 ? 2u : 0u) | (mu == 0 ? 4u : 0u);
      if (max_agg) {
        const double v = apply(imp, w, mu);
        if (v > best) {
          best = v;
          arg = r;
        }
      }
      h.mix_bits(bits);
    }
    return h.mix_bits(arg).value();
  };
  auto& br = ws.breaks_;
  br.clear();
  br.push_back(lo);
  for (double b : plan.smooth_breaks)
    if (b > lo && b < hi) br.push_back(b);
  br.push_back(hi);
  auto& edges = ws.cuts_;  // piece edges: breakpoints plus located kinks
  edges.clear();
  edges.push_back(lo);
  for (std::size_t i = 0; i + 1 < br.size(); ++i) {
    const double a = br[i], b = br[i + 1];
    double y0 = a;
    std::uint64_t s0 = signature(a + (b - a) * 1e-12);
    for (int g = 1; g <= kGrid; ++g) {
      const double y1 = g == kGrid ? b : a + (b - a) * g / kGrid;
      const std::uint64_t s1 = signature(g == kGrid ? b - (b - a) * 1e-12 : y1);
      if (s1 != s0) {
        double l = y0, r = y1;
        for (int it = 0; it < 60 && r - l > 1e-15 * std::max(1.0, std::fabs(l)); ++it) {
          const double m = 0.5 * (l + r);
          (signature(m) == s0 ? l : r) = m;
        }
        edges.push_back(0.5 * (l + r));
      }
      y0 = y1;
      s0 = s1;
    }
    edges.push_back(b);
  }
  auto mu = [&](double y) { return aggregated_membership(ws, j, y); };
  auto& pieces = ws.pieces_;  // here: (a, b, area, moment) of each smooth piece
  pieces.clear();
  double area = 0.0, moment = 0.0;
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    const double a = edges[i], b = edges[i + 1];
    if (!(b > a)) continue;
    const double pa = Quad::integrate(mu, a, b, kDepth, kTol);
    double pm = 0.0;
    // The moment about lo: a non-negative integrand, so that the relative tolerance stays
    // meaningful where y * mu(y) would integrate to about zero.
    if (fis_.defuzz() == Defuzz::centroid)
      pm = Quad::integrate([&](double y) { return (y - lo) * mu(y); }, a, b, kDepth, kTol);
    pieces.push_back(Piece{a, b, pa, pm});
    area += pa;
    moment += pm;
  }
  if (!(area > 0)) {
    pieces.clear();
    st = Status::no_rule_fired;
    return (lo + hi) / 2;
  }
  const double result = [&] {
    if (fis_.defuzz() == Defuzz::centroid) return lo + moment / area;
    // bisector: locate the piece, then solve int_a^y mu = rest with a bracketing root finder
    const double half = area / 2;
    double acc = 0.0;
    for (const Piece& pc : pieces) {
      if (acc + pc.ya >= half && pc.ya > 0) {
        const double a = pc.a, rest = half - acc;
        auto g = [&](double y) { return Quad::integrate(mu, a, y, kDepth, kTol) - rest; };
        std::uintmax_t iters = 100;
        const auto r = boost::math::tools::toms748_solve(
            g, a, pc.b, -rest, pc.ya - rest,
            [](double u, double v) {
              return std::fabs(u - v) <= 1e-14 * std::max(1.0, std::fabs(u));
            },
            iters);
        return 0.5 * (r.first + r.second);
      }
      acc += pc.ya;
    }
    return hi;
  }();
  pieces.clear();  // aggregated_pieces() is for the piecewise-linear path only
  return result;
}

}  // namespace ridelab::fuzzy
