#include "ridelab/fuzzy/term_cells.hpp"

#include <algorithm>
#include <limits>

#include "ridelab/fuzzy/term.hpp"

namespace ridelab::fuzzy {
namespace {

bool bounded(Shape s) noexcept {
  return s == Shape::trimf || s == Shape::trapmf;
}

// The closed support of a bounded term: mu is 0 outside it.
void support(const Term& t, double& lo, double& hi) noexcept {
  lo = t.params.front();
  hi = t.params.back();
}

}  // namespace

TermCells::TermCells(const Variable& var, const std::vector<bool>& used, std::uint32_t first_slot)
    : first_slot_(first_slot) {
  for (std::size_t t = 0; t < var.terms.size(); ++t)
    if (used[t] && bounded(var.terms[t].shape))
      knots_.insert(knots_.end(), var.terms[t].params.begin(), var.terms[t].params.end());
  std::sort(knots_.begin(), knots_.end());
  knots_.erase(std::unique(knots_.begin(), knots_.end()), knots_.end());
  constexpr double inf = std::numeric_limits<double>::infinity();
  knot_pairs_ = knots_;
  if (knot_pairs_.size() % 2 == 1) knot_pairs_.push_back(inf);
  for (std::uint32_t c = 0; c < cell_count(); ++c) {
    const bool point = c % 2 == 1;
    // the cell: the open interval (p, q), or the knot p = q
    const double p = point ? knots_[c / 2] : (c == 0 ? -inf : knots_[c / 2 - 1]);
    const double q = point ? p : (c / 2 == knots_.size() ? inf : knots_[c / 2]);
    const auto size = [](const auto& v) { return static_cast<std::uint32_t>(v.size()); };
    Range range{size(zero_), 0, size(linear_), 0, size(calls_), 0, size(listed_), 0};
    for (std::size_t t = 0; t < var.terms.size(); ++t) {
      if (!used[t]) continue;
      const Term& term = var.terms[t];
      const auto slot = static_cast<std::uint32_t>(first_slot_ + t);
      auto call = [&] {
        calls_.push_back(Call{slot, term.shape, static_cast<std::uint32_t>(params_.size()),
                              static_cast<std::uint32_t>(term.params.size())});
        params_.insert(params_.end(), term.params.begin(), term.params.end());
        listed_.push_back(slot);
      };
      if (!bounded(term.shape)) {
        call();
        continue;
      }
      double lo, hi;
      support(term, lo, hi);
      if (point) {
        if (lo <= p && p <= hi)
          call();
        else
          zero_.push_back(slot);
        continue;
      }
      if (q <= lo || p >= hi) {  // mu = 0 on (p, q)
        zero_.push_back(slot);
        continue;
      }
      const auto& k = term.params;
      // lo <= p < q <= hi, and every parameter is a knot: one region of the shape's formula
      Linear f{slot, 0.0, 1.0, 0.0, 1.0};
      if (term.shape == Shape::trimf) {
        if (q <= k[1])
          f = {slot, k[0], k[1] - k[0], 1.0, 0.0};  // (x - a) / (b - a)
        else
          f = {slot, k[2], k[1] - k[2], 1.0, 0.0};  // (c - x) / (c - b)
      } else {
        if (q <= k[1])
          f = {slot, k[0], k[1] - k[0], 1.0, 0.0};  // y1 = (x - a) / (b - a), y2 = 1
        else if (p >= k[2])
          f = {slot, k[3], k[2] - k[3], 1.0, 0.0};  // y1 = 1, y2 = (d - x) / (d - c)
      }
      linear_.push_back(f);
      listed_.push_back(slot);
    }
    range.zero_end = size(zero_);
    range.linear_end = size(linear_);
    range.call_end = size(calls_);
    range.listed_end = size(listed_);
    ranges_.push_back(range);
  }
}

void TermCells::call(double x, const Range& r, double* mu) const noexcept {
  for (std::uint32_t i = r.call_begin; i < r.call_end; ++i) {
    const Call& f = calls_[i];
    const double* p = params_.data() + f.begin;
    if (f.shape == Shape::trimf)
      mu[f.slot] = trimf_value(p[0], p[1], p[2], x);
    else if (f.shape == Shape::trapmf)
      mu[f.slot] = trapmf_value(p[0], p[1], p[2], p[3], x);
    else
      mu[f.slot] = membership(f.shape, std::span<const double>(p, f.n), x);
  }
}

}  // namespace ridelab::fuzzy
