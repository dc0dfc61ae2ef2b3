#pragma once
// The membership functions of one input, evaluated cell by cell.
//
// The knots of the terms with a bounded support (trimf, trapmf) split the real line into open
// intervals and the knots themselves: 2K + 1 cells for K distinct knots. Inside an open interval
// each such term is 0, 1 or one linear piece, known in advance; so a call finds the cell by K
// comparisons and computes only the terms that may be nonzero there, without branches. The
// results are bit for bit those of trimf_value and trapmf_value: the linear piece is the same
// division, (x - a) / (b - a) rising, (x - c) / (b - c) = (c - x) / (c - b) falling (IEEE
// subtraction and division are exactly symmetric in sign). At a knot, and for every other shape,
// the term's own function is called.
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "ridelab/fuzzy/fis.hpp"

namespace ridelab::fuzzy {

class TermCells {
 public:
  TermCells() = default;
  /// `used[t]` says whether term t of `var` is needed; its membership is written to
  /// mu[first_slot + t] by evaluate() (the unused slots are left alone).
  TermCells(const Variable& var, const std::vector<bool>& used, std::uint32_t first_slot);

  std::uint32_t cell_count() const noexcept {
    return static_cast<std::uint32_t>(2 * knots_.size() + 1);
  }
  /// The cell of x (not NaN): 2k + 1 when x is the k-th knot, 2k between knots k - 1 and k.
  std::uint32_t cell(double x) const noexcept {
    // two knots at a time (GCC and Clang vector extensions): a true comparison is -1 per lane
    using Doubles = double __attribute__((vector_size(16)));
    using Counts = std::int64_t __attribute__((vector_size(16)));
    const Doubles xv = {x, x};
    Counts c = {0, 0};
    for (std::size_t k = 0; k < knot_pairs_.size(); k += 2) {
      Doubles kv;
      std::memcpy(&kv, knot_pairs_.data() + k, sizeof kv);
      c -= (xv > kv) + (xv >= kv);
    }
    return static_cast<std::uint32_t>(c[0] + c[1]);
  }
  /// Writes the membership of every used term at x, in `cell`: zero for those not listed there.
  void evaluate(double x, std::uint32_t cell, double* mu) const noexcept {
    const Range& r = ranges_[cell];
    for (std::uint32_t i = r.zero_begin; i < r.zero_end; ++i)
      mu[zero_[i]] = 0.0;
    for (std::uint32_t i = r.linear_begin; i < r.linear_end; ++i) {
      const Linear& f = linear_[i];
      mu[f.slot] = ((x - f.o) / f.d) * f.s + f.t;
    }
    if (r.call_begin != r.call_end) call(x, r, mu);
  }
  /// The slots (first_slot + term) that may be nonzero in a cell; every other used term is 0.
  std::span<const std::uint32_t> listed(std::uint32_t cell) const noexcept {
    return {listed_.data() + ranges_[cell].listed_begin, listed_.data() + ranges_[cell].listed_end};
  }

 private:
  struct Linear {  // mu = ((x - o) / d) * s + t: a linear piece (s = 1, t = 0) or 1 (s = 0, t = 1)
    std::uint32_t slot;
    double o, d, s, t;
  };
  struct Call {  // mu = the term's own function
    std::uint32_t slot;
    Shape shape;
    std::uint32_t begin, n;  // its parameters: params_[begin, begin + n)
  };
  // per cell: its used slots that are 0, its linear terms, called terms and listed slots
  struct Range {
    std::uint32_t zero_begin, zero_end, linear_begin, linear_end, call_begin, call_end,
        listed_begin, listed_end;
  };
  void call(double x, const Range& r, double* mu) const noexcept;
  std::uint32_t first_slot_ = 0;
  std::vector<double> knots_;
  std::vector<double> knot_pairs_;  // knots_, padded to an even count with +inf (never below x)
  std::vector<Linear> linear_;
  std::vector<Call> calls_;
  std::vector<double> params_;
  std::vector<Range> ranges_;
  std::vector<std::uint32_t> listed_, zero_;
};

}  // namespace ridelab::fuzzy
