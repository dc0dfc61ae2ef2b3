#include "ridelab/codegen/codegen.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <utility>

#include "ridelab/codegen/data.hpp"
#include "ridelab/codegen/kernel_text.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/version.hpp"

// ---- writing the files ---------------------------------------------------------------------

namespace ridelab::codegen {

using detail::Data;
using detail::frac_bits;
using detail::io_bits;
using detail::io_max;
using detail::io_min;
using detail::is_fixed;
using detail::number;
using fuzzy::DefuzzMode;
using fuzzy::Fis;
using fuzzy::FisError;

namespace {

// Text for a C comment: no "*/" or "/*" (which would end it or nest one), printable ASCII only.
std::string comment_safe(std::string_view t) {
  std::string out;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += c;
    } else if (u < 0x20 || u >= 0x7f) {
      out += '?';
    } else if ((c == '*' || c == '/') && i + 1 < t.size() && t[i + 1] == (c == '*' ? '/' : '*')) {
      out += c;
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

// The shortest decimal that reads back as the same double (or float): 0.1, not
// 0.10000000000000001.
std::string real_literal(double v, bool as_float) {
  char buf[48];
  if (as_float) {
    const float f = static_cast<float>(v);
    for (int digits = 6; digits <= 9; ++digits) {
      std::snprintf(buf, sizeof buf, "%.*g", digits, static_cast<double>(f));
      if (std::strtof(buf, nullptr) == f) break;
    }
  } else {
    for (int digits = 15; digits <= 17; ++digits) {
      std::snprintf(buf, sizeof buf, "%.*g", digits, v);
      if (std::strtod(buf, nullptr) == v) break;
    }
  }
  std::string s = buf;
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  if (as_float) s += 'f';
  return s;
}

// The kernel as written into PREFIX.c: RL_NS(x) is x, the operation counters are gone.
std::string kernel_for_file(std::string_view text) {
  static const std::regex ns(R"(RL_NS\((\w+)\))");
  std::string out;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    std::string line(text.substr(at, end - at));
    at = end + 1;
    const auto first = line.find_first_not_of(' ');
    if (first != std::string::npos && (line.compare(first, 7, "RL_OPS(") == 0 ||
                                       line.find("unsigned long ops;") != std::string::npos))
      continue;
    out += std::regex_replace(line, ns, "$1");
    out += '\n';
  }
  return out;
}

struct Emitter {
  std::string text;
  std::size_t bytes = 0;
  std::vector<std::pair<std::string, std::string>> fields;  // model field = array

  template <class T, class F>
  void array(const std::string& field, const char* ctype, std::size_t elem_bytes,
             const std::vector<T>& v, F format) {
    if (v.empty()) return;
    const std::string name = "rl_tab_" + field;
    text += "static const " + std::string(ctype) + " " + name + "[" + std::to_string(v.size()) +
            "] = {";
    std::size_t col = 1000;
    for (std::size_t i = 0; i < v.size(); ++i) {
      std::string item = format(v[i]);
      if (i + 1 < v.size()) item += ',';
      if (col + item.size() + 1 > 96) {
        text += "\n   ";
        col = 3;
      }
      text += ' ' + item;
      col += item.size() + 1;
    }
    text += "};\n";
    bytes += v.size() * elem_bytes;
    fields.emplace_back(field, name);
  }
};

// The settings as the caller spells them: "--name P --scalar double ..." from the command line.
std::string options_text(const CodegenOptions& opt, const std::string& prefix) {
  const Spelling& sp = opt.spelling;
  std::string s = detail::setting(sp, "name", prefix) + " " + detail::scalar_flag(opt.scalar, sp) +
                  " " +
                  detail::setting(sp, "centroid", std::string(fuzzy::to_string(opt.centroid)));
  if (opt.centroid == DefuzzMode::sampled)
    s += " " + detail::setting(sp, "points", std::to_string(opt.points));
  if (!opt.table.empty()) {
    std::string grid;
    for (std::size_t i = 0; i < opt.table.size(); ++i)
      grid += (i ? "," : "") + std::to_string(opt.table[i]);
    s += " " + detail::setting(sp, "table", grid);
  }
  return s;
}

std::string io_ctype(Scalar s) {
  switch (s) {
    case Scalar::double_:
      return "double";
    case Scalar::float_:
      return "float";
    case Scalar::q15:
      return "int16_t";
    case Scalar::q31:
      return "int32_t";
  }
  return "double";
}

}  // namespace

Generated generate(const Fis& fis, const CodegenOptions& options, std::string_view source) {
  Generated g;
  g.prefix = options.name.empty() ? c_identifier(fis.name()) : options.name;
  if (!is_c_identifier(g.prefix))
    throw FisError("codegen: " + spell(options.spelling, "name") + " '" + g.prefix +
                       "' is not a valid C identifier for the prefix (letters, digits and '_', "
                       "not starting with a digit, not a C keyword, not reserved (__x, _X), not "
                       "starting with rl_, at most " +
                       std::to_string(kMaxPrefix) +
                       " characters: PREFIX_evaluate must stay within C99's 31 significant "
                       "characters of an external name)",
                   std::string(source));
  if (options.centroid == DefuzzMode::sampled && options.points < 2)
    throw FisError("codegen: " + spell(options.spelling, "points") + " must be at least 2",
                   std::string(source));
  const CompiledModel cm(fis, options, source);
  g.accuracy = measure(fis, options, cm);
  for (const auto& o : g.accuracy.outputs)
    if (!std::isfinite(o.bound_rel) || !std::isfinite(o.max_abs))
      throw FisError("codegen: output '" + o.name +
                         "': the error against the engine is not "
                         "finite (" +
                         number(o.max_abs) + "): " + std::string(to_string(options.scalar)) +
                         " cannot represent this FIS; try " +
                         detail::setting(options.spelling, "scalar", "double"),
                     std::string(source));
  const Data& d = cm.impl_->data;
  const Scalar s = options.scalar;
  const bool fixed = is_fixed(s), as_float = s == Scalar::float_;
  const std::string P = g.prefix;
  std::string PU = P;
  for (char& c : PU)
    c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));

  // the constant tables
  Emitter e;
  auto ints = [](auto v) { return std::to_string(v); };
  auto reals = [as_float](double v) { return real_literal(v, as_float); };
  const std::size_t real_bytes = as_float ? 4 : 8;
  const std::size_t deg_bytes = s == Scalar::q15 ? 4 : 8, io_bytes = s == Scalar::q15 ? 2 : 4;
  e.array("term_begin", "int", 4, d.term_begin, ints);
  e.array("ante_term", "short", 2, d.ante_term, ints);
  e.array("ante_not", "unsigned char", 1, d.ante_not, ints);
  e.array("ante_hedge", "unsigned char", 1, d.ante_hedge, ints);
  e.array("rule_or", "unsigned char", 1, d.rule_or, ints);
  e.array("cons_slot", "short", 2, d.cons_slot, ints);
  e.array("slot_begin", "int", 4, d.slot_begin, ints);
  if (d.use_sugeno) {
    e.array("slot_not", "unsigned char", 1, d.slot_not, ints);
    e.array("slot_hedge", "unsigned char", 1, d.slot_hedge, ints);
    e.array("slot_linear", "unsigned char", 1, d.slot_linear, ints);
    e.array("slot_param", "int", 4, d.slot_param, ints);
  }
  e.array("grid", "int", 4, d.grid, ints);
  if (!fixed) {
    e.array("in_min", "rl_real", real_bytes, d.in_min, reals);
    e.array("in_max", "rl_real", real_bytes, d.in_max, reals);
    if (!d.table_mode) {
      e.array("term_shape", "unsigned char", 1, d.term_shape, ints);
      e.array("param_begin", "int", 4, d.param_begin, ints);
      // padded: gcc 12 -O2 -Warray-bounds reads the switch's other shapes' p[3] into a
      // one-term FIS's three parameters
      std::vector<double> padded = d.params;
      padded.insert(padded.end(), 4, 0.0);
      e.array("params", "rl_real", real_bytes, padded, reals);
      e.array("weight", "rl_real", real_bytes, d.weight_r, reals);
      e.array("out_mid", "rl_real", real_bytes, d.out_mid_r, reals);
      e.array("out_min", "rl_real", real_bytes, d.out_min, reals);
      e.array("out_max", "rl_real", real_bytes, d.out_max, reals);
      e.array("table", "rl_real", real_bytes, d.table_r, reals);
      e.array("support", "int", 4, d.support_r, ints);
      e.array("xs", "rl_real", real_bytes, d.xs_r, reals);
      e.array("knot_begin", "int", 4, d.knot_begin, ints);
      e.array("knot_x", "rl_real", real_bytes, d.knot_x, reals);
      e.array("knot_y", "rl_real", real_bytes, d.knot_y, reals);
      e.array("sparams", "rl_real", real_bytes, d.sparams_r, reals);
    }
    e.array("grid_values", "rl_real", real_bytes, d.grid_r, reals);
  } else {
    if (!d.table_mode) {
      e.array("trap", "rl_wide", 8, d.trap, ints);
      if (d.use_power_curve) {
        e.array("ante_power", "short", 2, d.ante_power, ints);
        e.array("hedge_key", "short", 2, d.hedge_key, ints);
        e.array("hedge_curve", "rl_deg", deg_bytes, d.hedge_curve_q, ints);
      }
      if (d.use_curve) {
        e.array("term_curve", "int", 4, d.term_curve, ints);
        e.array("curve", "rl_deg", deg_bytes, d.curve_q, ints);
      }
      e.array("weight", "rl_deg", deg_bytes, d.weight_q, ints);
      e.array("out_mid", "rl_io", io_bytes, d.out_mid_q, ints);
      e.array("table", "rl_deg", deg_bytes, d.table_q, ints);
      e.array("support", "int", 4, d.support_q, ints);
      e.array("xs", "rl_wide", 8, d.xs_q, ints);
      e.array("xs_abs_rank", "unsigned int", 4, d.xs_abs_rank, ints);
      e.array("sparams", "rl_wide", 8, d.sparams_q, ints);
    }
    e.array("grid_values", "rl_io", io_bytes, d.grid_q, ints);
  }
  g.table_bytes = e.bytes;

  // the comment both files start with
  const auto& acc = g.accuracy;
  std::string about;
  about += " * Generated by ridelab " + std::string(kVersion) +
           " (`ridelab fis codegen`); do not edit.\n";
  about += " * Source: " + std::string(source) + " (FIS '" + fis.name() + "', " +
           std::string(fuzzy::to_string(fis.type())) + ", " + std::to_string(fis.inputs().size()) +
           (fis.inputs().size() == 1 ? " input, " : " inputs, ") +
           std::to_string(fis.outputs().size()) +
           (fis.outputs().size() == 1 ? " output, " : " outputs, ") +
           std::to_string(fis.rules().size()) + " rules)\n";
  about += " * Options: " + options_text(options, P) + "\n";
  about += " * Method: " +
           std::string(d.table_mode ? "a lookup table of the engine's outputs on an even grid, "
                                      "multilinear interpolation between its points"
                       : d.sugeno   ? "Sugeno inference"
                       : d.exact    ? "Mamdani inference, exact centroid (closed-form "
                                      "integrals of the piecewise-linear sets)"
                                    : "Mamdani inference, sampled defuzzification (MATLAB's)") +
           "; inputs are clamped to their ranges.\n";
  if (fixed) {
    const int bits = io_bits(s);
    about += " * Scalar: " + std::string(to_string(s)) +
             ", integer-only arithmetic. Every input and output is\n" + " *   an int" +
             std::to_string(bits) + "_t code q scaled to its variable's range:\n" +
             " *   x = MIN + (q - CODE_MIN) * (MAX - MIN) / (CODE_MAX - CODE_MIN), CODE_MIN = -2^" +
             std::to_string(bits - 1) + ", CODE_MAX = 2^" + std::to_string(bits - 1) +
             " - 1,\n *   so CODE_MIN is MIN and CODE_MAX is MAX. Degrees are Q" +
             std::to_string(frac_bits(s)) + " internally; outputs saturate at the range ends.\n";
  } else {
    about += " * Scalar: " + std::string(to_string(s)) +
             ", inputs and outputs in the variables' units.\n";
  }
  about += " * Accuracy against ridelab's engine with the same options, measured on " +
           std::to_string(acc.checked()) + " check inputs\n *   (" +
           std::to_string(acc.random_inputs) + " random, " + std::to_string(acc.knot_inputs) +
           " at the knots" +
           (acc.grid_inputs ? ", " + std::to_string(acc.grid_inputs) + " on a denser grid" : "") +
           "), as the input the C function receives:\n";
  for (std::size_t j = 0; j < acc.outputs.size(); ++j) {
    const auto& o = acc.outputs[j];
    about += " *   output '" + o.name + "': max error " + number(o.max_abs) + " (" +
             number(o.max_rel) + " of its range); bit-identical on " + std::to_string(o.identical) +
             "; bound stated: " + number(o.bound_rel) + " of the range\n";
    if (o.nan_both)
      about += " *     (on " + std::to_string(o.nan_both) +
               " of them the engine gives NaN, and so does the code: left out)\n";
    if (o.nan_mismatch)
      about += " *     (on " + std::to_string(o.nan_mismatch) +
               " of them one side was NaN and the other not, e.g. a 0/0 in an operator: left "
               "out)\n";
  }
  about += " * Worst path: " + std::to_string(acc.worst_ops) +
           " arithmetic operations (+ - * / and compares of values, the most over the check "
           "inputs).\n";
  about += " * Constant tables: " + std::to_string(g.table_bytes) + " bytes.\n";
  about = comment_safe(about);
  double bound = 0;
  for (const auto& o : acc.outputs)
    bound = std::max(bound, o.bound_rel);

  // PREFIX.h
  std::string& h = g.header;
  h += "/* " + P + ".h: a fuzzy inference system as dependency-free C99.\n" + about + " */\n";
  h += "#ifndef " + PU + "_H\n#define " + PU + "_H\n\n#include <stdint.h>\n\n";
  h += "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";
  h += "#define " + PU + "_NUM_INPUTS " + std::to_string(fis.inputs().size()) + "\n";
  h += "#define " + PU + "_NUM_OUTPUTS " + std::to_string(fis.outputs().size()) + "\n";
  if (P != PU)  // the counts under the prefix as given too: PREFIX_evaluate(in[PREFIX_NUM_INPUTS])
    h += "#define " + P + "_NUM_INPUTS " + PU + "_NUM_INPUTS\n#define " + P + "_NUM_OUTPUTS " + PU +
         "_NUM_OUTPUTS\n";
  for (std::size_t i = 0; i < fis.inputs().size(); ++i) {
    const auto& v = fis.inputs()[i];
    h += "/* input " + std::to_string(i) + ": '" + comment_safe(v.name) + "' */\n";
    h += "#define " + PU + "_INPUT" + std::to_string(i) + "_MIN (" + real_literal(v.min, false) +
         ")\n";
    h += "#define " + PU + "_INPUT" + std::to_string(i) + "_MAX (" + real_literal(v.max, false) +
         ")\n";
  }
  for (std::size_t j = 0; j < fis.outputs().size(); ++j) {
    const auto& v = fis.outputs()[j];
    h += "/* output " + std::to_string(j) + ": '" + comment_safe(v.name) + "' */\n";
    h += "#define " + PU + "_OUTPUT" + std::to_string(j) + "_MIN (" + real_literal(v.min, false) +
         ")\n";
    h += "#define " + PU + "_OUTPUT" + std::to_string(j) + "_MAX (" + real_literal(v.max, false) +
         ")\n";
  }
  if (fixed) {
    h += "#define " + PU + "_CODE_MIN (" + std::to_string(static_cast<long long>(io_min(s))) +
         (s == Scalar::q31 ? "L" : "") + ")\n";
    h += "#define " + PU + "_CODE_MAX (" + std::to_string(static_cast<long long>(io_max(s))) +
         (s == Scalar::q31 ? "L" : "") + ")\n";
  }
  h += "/* the largest error against the engine, over each output's range (see above) */\n";
  h += "#define " + PU + "_ERROR_BOUND " + real_literal(bound, false) + "\n";
  h += "#define " + PU + "_OK 0\n";
  h += "#define " + PU + "_NO_RULE_FIRED 1 /* an output is its range's midpoint, as in MATLAB */\n";
  if (!fixed)
    h += "#define " + PU +
         "_INVALID_INPUT 2 /* an input was NaN or infinite: the outputs are NaN */\n";
  h += "\n/* Evaluates the FIS: returns " + PU +
       "_OK or the flag above (the worst over the outputs). */\n";
  const std::string io = io_ctype(s);
  const std::string signature = "int " + P + "_evaluate(const " + io + " in[" + PU +
                                "_NUM_INPUTS], " + io + " out[" + PU + "_NUM_OUTPUTS])";
  h += signature + ";\n\n#ifdef __cplusplus\n}\n#endif\n\n#endif /* " + PU + "_H */\n";

  // PREFIX.c
  std::string& c = g.source;
  c += "/* " + P + ".c: a fuzzy inference system as dependency-free C99 (" + P + ".h).\n" + about +
       " * No allocation, no recursion, no global mutable state: the scratch is on the stack.\n "
       "*/\n";
  c += "#include \"" + P + ".h\"\n\n#include <stddef.h>\n#include <stdint.h>\n";
  const bool math = !fixed && !d.table_mode && (d.use_smooth || d.use_pow);
  if (math) c += "#include <math.h>\n";
  c += "\n#define RL_DOUBLE 0\n#define RL_FLOAT 1\n#define RL_Q15 2\n#define RL_Q31 3\n";
  c += std::string("#define RL_KIND ") +
       (s == Scalar::double_  ? "RL_DOUBLE"
        : s == Scalar::float_ ? "RL_FLOAT"
        : s == Scalar::q15    ? "RL_Q15"
                              : "RL_Q31") +
       "\n";
  auto flag = [&](const char* name, bool on) {
    c += std::string("#define ") + name + (on ? " 1\n" : " 0\n");
  };
  flag("RL_USE_TABLE", d.table_mode);
  flag("RL_USE_SMOOTH", d.use_smooth);
  flag("RL_USE_POW", d.use_pow);
  flag("RL_USE_SQRT", d.use_sqrt);
  flag("RL_USE_CURVE", d.use_curve);
  flag("RL_USE_POWER_CURVE", d.use_power_curve);
  flag("RL_USE_SAMPLED", d.use_sampled);
  flag("RL_USE_EXACT", d.use_exact);
  flag("RL_USE_SUGENO", d.use_sugeno);
  flag("RL_USE_BISECTOR", d.use_bisector);
  flag("RL_USE_MAXIMA", d.use_maxima);
  c += "#define RL_MAX_INPUTS " + std::to_string(std::max(1, d.num_inputs)) + "\n\n";
  c += kernel_for_file(kernel_types_text);
  c += "\n";
  c += kernel_for_file(kernel_code_text);
  c += "\n/* ---- the FIS "
       "---------------------------------------------------------------------------- */\n";
  c += e.text;
  c += "\nstatic const rl_model rl_the_model = {\n";
  c += "    .num_inputs = " + std::to_string(d.num_inputs) + ",\n";
  c += "    .num_outputs = " + std::to_string(d.num_outputs) + ",\n";
  c += "    .num_rules = " + std::to_string(d.num_rules) + ",\n";
  c += "    .sugeno = " + std::to_string(d.sugeno) + ",\n";
  c += "    .and_op = " + std::to_string(d.and_op) + ",\n";
  c += "    .or_op = " + std::to_string(d.or_op) + ",\n";
  c += "    .imp_op = " + std::to_string(d.imp_op) + ",\n";
  c += "    .agg_op = " + std::to_string(d.agg_op) + ",\n";
  c += "    .defuzz = " + std::to_string(d.defuzz) + ",\n";
  c += "    .exact = " + std::to_string(d.exact) + ",\n";
  c += "    .points = " + std::to_string(d.points) + ",\n";
  if (d.use_curve) c += "    .curve_points = " + std::to_string(d.curve_points) + ",\n";
  if (d.use_power_curve)
    c += "    .hedge_n = " + std::to_string(d.hedge_key.size()) +
         ",\n    .hedge_points = " + std::to_string(d.hedge_points) + ",\n";
  for (const auto& [field, name] : e.fields)
    c += "    ." + field + " = " + name + ",\n";
  c += "};\n\n";
  // at least 2: gcc 12 -O2 -Warray-bounds misreads loops from 1 over one-element arrays
  auto size = [](std::size_t n) { return std::to_string(std::max<std::size_t>(n, 2)); };
  c += signature + " {\n";
  if (d.table_mode) {
    c += "  rl_scratch s;\n  s.mu = NULL;\n  s.w = NULL;\n  s.agg = NULL;\n  s.slot_w = NULL;\n"
         "  s.fired = NULL;\n";
    if (!fixed)
      c += "  s.brk = NULL;\n  s.set_w = NULL;\n  s.set_slot = NULL;\n  s.ga = NULL;\n  s.gb = "
           "NULL;\n";
  } else {
    c += "  rl_deg mu[" + size(d.num_terms) + "];\n";
    c += "  rl_deg w[" + size(static_cast<std::size_t>(d.num_rules)) + "];\n";
    if (d.use_sampled) {
      c += "  rl_deg agg[" + size(static_cast<std::size_t>(d.points)) + "], slot_w[" +
           size(d.max_slots) + "];\n";
      c += "  int fired[" + size(static_cast<std::size_t>(d.num_rules)) + "];\n";
    }
    if (d.use_exact) {
      c += "  rl_real brk[" + size(d.max_breaks) + "], set_w[" + size(d.max_sets) + "], ga[" +
           size(d.max_sets) + "], gb[" + size(d.max_sets) + "];\n";
      c += "  int set_slot[" + size(d.max_sets) + "];\n";
    }
    c += "  rl_scratch s;\n  s.mu = mu;\n  s.w = w;\n";
    c += d.use_sampled ? "  s.agg = agg;\n  s.slot_w = slot_w;\n  s.fired = fired;\n"
                       : "  s.agg = NULL;\n  s.slot_w = NULL;\n  s.fired = NULL;\n";
    if (!fixed) {
      if (d.use_exact)
        c += "  s.brk = brk;\n  s.set_w = set_w;\n  s.set_slot = set_slot;\n  s.ga = ga;\n  s.gb = "
             "gb;\n";
      else
        c += "  s.brk = NULL;\n  s.set_w = NULL;\n  s.set_slot = NULL;\n  s.ga = NULL;\n  s.gb = "
             "NULL;\n";
    }
  }
  c += "  return rl_eval(&rl_the_model, in, out, &s);\n}\n";
  return g;
}

}  // namespace ridelab::codegen
