#pragma once
// A FIS with the linear scaling of its inputs and outputs folded in: given G(u) = k * F(s * u) + b
// (input i scaled by s_i, output j by k_j), the FIS that computes G itself, in the physical
// units of u and G. A fuzzy controller is such a G (control/controller.hpp, FuzzyMapping); its
// folded FIS is what `ridelab tune` writes as best_NAME.fis and what `fis plot/view
// --controller` show, readable by MATLAB and Octave. Exact up to rounding (one or two ulps of
// each term's parameters, and the centroid's sums in another order): the shapes are rescaled,
// not resampled. A negative scale mirrors a variable: trimf, trapmf, pimf and gauss2mf reverse
// their parameters, smf and zmf (and linsmf and linzmf) trade places.
#include <span>

#include "ridelab/fuzzy/fis.hpp"

namespace ridelab::fuzzy {

/// `input_scale`: one nonzero finite factor per input (u_i = x_i / s_i, the FIS's x = s u);
/// `output_scale`: one per output, and `output_offset` none or one per output (the result is
/// k F + b: a gain schedule's kp (1 + range d)). Throws FisError for a zero or non-finite scale,
/// a count that does not match, or an offset on a Sugeno wtsum output (a sum of the rules'
/// levels: an offset is not a shift of it).
Fis scaled_fis(const Fis& fis, std::span<const double> input_scale,
               std::span<const double> output_scale, std::span<const double> output_offset = {});

}  // namespace ridelab::fuzzy
