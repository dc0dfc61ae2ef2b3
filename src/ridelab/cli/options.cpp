// Options shared by several subcommands.
#include <charconv>
#include <cstdint>
#include <limits>

#include "ridelab/cli/commands.hpp"
#include "ridelab/limits.hpp"
#include "ridelab/text.hpp"

namespace ridelab::cli {

void add_threads_option(CLI::App* app, std::size_t& threads, const std::string& help) {
  app->add_option_function<long long>(
         "--threads", [&threads](long long n) { threads = static_cast<std::size_t>(n); },
         help + " (1 ... " + std::to_string(kMaxThreads) + "; default or 0: all cores)")
      ->check(CLI::Range(0LL, kMaxThreads));
}

void add_force_flag(CLI::App* app, bool& force) {
  app->add_flag("--force", force,
                "Replace the output folder even if ridelab did not write it (never a file, the "
                "current folder, or a folder that holds the inputs)");
}

std::string unsigned_text_problem(std::string& text) {
  const std::string expected = "expected a whole number 0 ... " +
                               std::to_string(std::numeric_limits<std::uint64_t>::max()) +
                               " in decimal digits, got " + excerpt(text);
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
    return expected + (text.starts_with('-') ? " (a count or a seed is never negative)" : "");
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return expected;
  text = std::to_string(v);  // no leading zero: CLI11 would read "010" as octal 8
  return "";
}

std::string signed_text_problem(std::string& text) {
  const std::string expected = "expected a whole number in decimal digits, got " + excerpt(text);
  const std::size_t digits = text.starts_with('-') ? 1 : 0;
  if (text.size() == digits || text.find_first_not_of("0123456789", digits) != std::string::npos)
    return expected;
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return expected;
  text = std::to_string(v);  // as above: "010" is ten, not octal 8
  return "";
}

void check_integer_options(CLI::App& app) {
  for (CLI::Option* o : app.get_options()) {
    const std::string type = o->get_type_name();  // "UINT", then its checks' descriptions
    if (type == "UINT" || type.starts_with("UINT:"))
      o->transform(CLI::Validator(unsigned_text_problem, "", "unsigned"));
    else if (type == "INT" || type.starts_with("INT:"))
      o->transform(CLI::Validator(signed_text_problem, "", "integer"));
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    check_integer_options(*sub);
}

}  // namespace ridelab::cli
