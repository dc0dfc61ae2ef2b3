// The FIS viewer's engine: ridelab's fuzzy/ compiled to WebAssembly by Debian's emscripten and
// embedded in view.html (viewer/page.hpp). The page computes every number it shows here, with
// the engine `ridelab fis eval` runs: the crisp outputs (as %.17g, the digits `fis eval`
// prints), each rule's antecedent degrees, strength and implied set, the aggregated set and the
// surfaces. Only this file and fuzzy/ are compiled for the page; nothing here runs natively.
//
// The C interface (strings in and out are UTF-8; results live until the next call):
//   rl_load(fis_text, exact, points, as_is)  0, or -1 with rl_error()
//   rl_describe()                            JSON: the FIS, its rules in words, term curves
//   rl_eval(inputs)                          JSON: outputs, statuses, per rule, aggregated sets
//   rl_surface(output, ix, iy, n, inputs)    n x n outputs over inputs ix, iy (row-major in
//                                            iy), the others at inputs[]; a pointer to doubles
#include <emscripten/emscripten.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "ridelab/fuzzy/describe.hpp"
#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/fuzzy/fis_io.hpp"

namespace {

using namespace ridelab::fuzzy;

constexpr int kCurvePoints = 201;  // the display curves of terms and sets

std::unique_ptr<Engine> g_engine;
std::unique_ptr<Workspace> g_ws;
std::string g_error, g_out;
std::vector<double> g_surface;

std::string num(double v, const char* fmt = "%.17g") {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (const unsigned char c : s) {
    if (c == '"' || c == '\\') {
      q += '\\';
      q += static_cast<char>(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      q += buf;
    } else {
      q += static_cast<char>(c);
    }
  }
  return q + "\"";
}

std::string clause_json(const Clause& c) {
  if (!c.used()) return "null";
  return "{\"term\":" + std::to_string(c.term) + ",\"not\":" + (c.negated ? "true" : "false") +
         ",\"hedge\":" + num(c.hedge_exponent()) + "}";
}

bool has_curve(const Term& t) {
  return t.shape != Shape::constant && t.shape != Shape::linear;
}

std::string variable_json(const Variable& v) {
  std::string s = "{\"name\":" + quoted(v.name) + ",\"min\":" + num(v.min) +
                  ",\"max\":" + num(v.max) + ",\"x\":[";
  for (int k = 0; k < kCurvePoints; ++k)
    s += (k ? "," : "") + num(v.min + (v.max - v.min) * k / (kCurvePoints - 1), "%.9g");
  s += "],\"terms\":[";
  for (std::size_t t = 0; t < v.terms.size(); ++t) {
    const Term& term = v.terms[t];
    s += std::string(t ? "," : "") + "{\"name\":" + quoted(term.name) +
         ",\"shape\":" + quoted(std::string(to_string(term.shape))) + ",\"params\":[";
    for (std::size_t i = 0; i < term.params.size(); ++i)
      s += (i ? "," : "") + num(term.params[i]);
    s += "],\"mu\":";
    if (has_curve(term)) {
      s += "[";
      for (int k = 0; k < kCurvePoints; ++k)
        s += (k ? "," : "") +
             num(membership(term, v.min + (v.max - v.min) * k / (kCurvePoints - 1)), "%.6g");
      s += "]";
    } else {
      s += "null";
    }
    s += "}";
  }
  return s + "]}";
}

}  // namespace

extern "C" {

EMSCRIPTEN_KEEPALIVE const char* rl_error() {
  return g_error.c_str();
}

EMSCRIPTEN_KEEPALIVE int rl_load(const char* text, int exact, int points, int as_is) {
  try {
    EvalOptions o;
    o.mode = exact ? DefuzzMode::exact : DefuzzMode::sampled;
    o.points = static_cast<std::size_t>(points);
    o.out_of_range = as_is ? InputPolicy::as_is : InputPolicy::clamp;
    auto e = std::make_unique<Engine>(parse_fis(text, "view.html"), o);
    g_ws = std::make_unique<Workspace>(e->make_workspace());
    g_engine = std::move(e);
    return 0;
  } catch (const std::exception& e) {
    g_error = e.what();
    return -1;
  }
}

EMSCRIPTEN_KEEPALIVE const char* rl_describe() {
  const Fis& f = g_engine->fis();
  const auto& o = g_engine->options();
  g_out = "{\"name\":" + quoted(f.name()) +
          ",\"type\":" + quoted(std::string(to_string(f.type()))) +
          ",\"and\":" + quoted(std::string(to_string(f.and_method()))) +
          ",\"or\":" + quoted(std::string(to_string(f.or_method()))) +
          ",\"implication\":" + quoted(std::string(to_string(f.implication()))) +
          ",\"aggregation\":" + quoted(std::string(to_string(f.aggregation()))) +
          ",\"defuzz\":" + quoted(std::string(to_string(f.defuzz()))) +
          ",\"centroid\":" + quoted(std::string(to_string(o.mode))) +
          ",\"points\":" + std::to_string(o.points) +
          ",\"out_of_range\":" + quoted(std::string(to_string(o.out_of_range))) + ",\"inputs\":[";
  for (std::size_t i = 0; i < f.inputs().size(); ++i)
    g_out += (i ? "," : "") + variable_json(f.inputs()[i]);
  g_out += "],\"outputs\":[";
  for (std::size_t j = 0; j < f.outputs().size(); ++j)
    g_out += (j ? "," : "") + variable_json(f.outputs()[j]);
  g_out += "],\"rules\":[";
  for (std::size_t r = 0; r < f.rules().size(); ++r) {
    const Rule& rule = f.rules()[r];
    g_out += std::string(r ? "," : "") + "{\"text\":" + quoted(rule_text(f, r)) +
             ",\"weight\":" + num(rule.weight) + ",\"connection\":\"" +
             (rule.connection == Connection::and_ ? "and" : "or") + "\",\"antecedents\":[";
    for (std::size_t i = 0; i < rule.antecedents.size(); ++i)
      g_out += (i ? "," : "") + clause_json(rule.antecedents[i]);
    g_out += "],\"consequents\":[";
    for (std::size_t j = 0; j < rule.consequents.size(); ++j)
      g_out += (j ? "," : "") + clause_json(rule.consequents[j]);
    g_out += "]}";
  }
  g_out += "]}";
  return g_out.c_str();
}

EMSCRIPTEN_KEEPALIVE const char* rl_eval(const double* inputs) {
  const Fis& f = g_engine->fis();
  const std::size_t ni = f.inputs().size(), no = f.outputs().size();
  std::vector<double> in(inputs, inputs + ni), out(no);
  const Status worst = g_engine->evaluate(in, out, *g_ws);
  const auto eff = g_ws->effective_inputs();
  const auto w = g_ws->rule_strengths();
  const bool mamdani = f.type() == FisType::mamdani;
  g_out = "{\"outputs\":[";
  for (std::size_t j = 0; j < no; ++j)  // the digits `ridelab fis eval` prints
    g_out += std::string(j ? "," : "") + "\"" + num(out[j]) + "\"";
  g_out += "],\"status\":[";
  for (std::size_t j = 0; j < no; ++j)
    g_out += std::string(j ? "," : "") + "\"" + std::string(to_string(g_ws->statuses()[j])) + "\"";
  g_out += "],\"worst\":\"" + std::string(to_string(worst)) + "\",\"effective\":[";
  for (std::size_t i = 0; i < ni; ++i)
    g_out += (i ? "," : "") + num(eff[i]);
  g_out += "],\"rules\":[";
  for (std::size_t r = 0; r < f.rules().size(); ++r) {
    const Rule& rule = f.rules()[r];
    g_out += std::string(r ? "," : "") + "{\"strength\":" + num(w[r]) + ",\"degrees\":[";
    for (std::size_t i = 0; i < ni; ++i) {
      const Clause& c = rule.antecedents[i];
      const double mu =
          c.used() && std::isfinite(eff[i])
              ? clause_degree(
                    membership(f.inputs()[i].terms[static_cast<std::size_t>(c.term)], eff[i]),
                    c.negated, c.hedge_code)
              : NAN;
      g_out += (i ? "," : "") + (c.used() ? num(mu) : std::string("null"));
    }
    g_out += "],\"implied\":[";
    for (std::size_t j = 0; j < no; ++j) {
      const Clause& c = rule.consequents[j];
      const Variable& v = f.outputs()[j];
      if (j) g_out += ",";
      if (!c.used()) {
        g_out += "null";
        continue;
      }
      const Term& t = v.terms[static_cast<std::size_t>(c.term)];
      if (!mamdani) {  // a Sugeno rule's output level at these inputs
        double z = t.params.empty() ? 0.0 : t.params.back();
        if (t.shape == Shape::linear)
          for (std::size_t i = 0; i < ni; ++i)
            z += t.params[i] * eff[i];
        g_out += "{\"z\":" + num(z) + "}";
        continue;
      }
      g_out += "[";
      for (int k = 0; k < kCurvePoints; ++k) {
        const double y = v.min + (v.max - v.min) * k / (kCurvePoints - 1);
        const double mu = clause_degree(membership(t, y), c.negated, c.hedge_code);
        g_out += (k ? "," : "") + num(apply(f.implication(), w[r], mu), "%.6g");
      }
      g_out += "]";
    }
    g_out += "]}";
  }
  g_out += "],\"aggregated\":[";
  for (std::size_t j = 0; j < no; ++j) {
    const Variable& v = f.outputs()[j];
    if (j) g_out += ",";
    if (!mamdani) {
      g_out += "null";
      continue;
    }
    g_out += "[";
    for (int k = 0; k < kCurvePoints; ++k)
      g_out += (k ? "," : "") + num(g_engine->aggregated_membership(
                                        *g_ws, j, v.min + (v.max - v.min) * k / (kCurvePoints - 1)),
                                    "%.6g");
    g_out += "]";
  }
  g_out += "]}";
  return g_out.c_str();
}

EMSCRIPTEN_KEEPALIVE const double* rl_surface(int output, int ix, int iy, int n,
                                              const double* inputs) {
  const Fis& f = g_engine->fis();
  const std::size_t ni = f.inputs().size(), no = f.outputs().size();
  std::vector<double> in(inputs, inputs + ni), out(no);
  const Variable& vx = f.inputs()[static_cast<std::size_t>(ix)];
  const Variable& vy = f.inputs()[static_cast<std::size_t>(iy)];
  g_surface.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0.0);
  for (int b = 0; b < n; ++b)
    for (int a = 0; a < n; ++a) {
      in[static_cast<std::size_t>(ix)] = vx.min + (vx.max - vx.min) * a / (n - 1);
      in[static_cast<std::size_t>(iy)] = vy.min + (vy.max - vy.min) * b / (n - 1);
      g_engine->evaluate(in, out, *g_ws);
      g_surface[static_cast<std::size_t>(b * n + a)] = out[static_cast<std::size_t>(output)];
    }
  return g_surface.data();
}

}  // extern "C"
