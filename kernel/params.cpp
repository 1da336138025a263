#include "kernel/params.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

namespace aerobpm {

namespace {
std::string range_text(const ParamSpec& s) { return fmt::format("[{}, {}]", s.min, s.max); }

KeyRow row(const ParamSpec& s, std::string default_text, std::string range) {
  return {fmt::format("`{}`", s.key), s.absent.empty() ? std::move(default_text) : std::string(s.absent),
          std::move(range), std::string(s.meaning)};
}

double parse(const std::string& text) {
  double v = 0.0;
  std::from_chars(text.data(), text.data() + text.size(), v);
  return v;
}
}  // namespace

KeyRow key_row(const ParamSpec& s, double si_default) { return row(s, toml_value(s, si_default), range_text(s)); }
KeyRow key_row(const ParamSpec& s, long long v) { return row(s, fmt::format("{}", v), range_text(s)); }
KeyRow key_row(const ParamSpec& s, bool v) { return row(s, v ? "true" : "false", "bool"); }
KeyRow key_row(const KeyDoc& d, std::string default_text) {
  return {fmt::format("`{}`", d.key), std::move(default_text), std::string(d.accepts), std::string(d.meaning)};
}

std::string key_table(std::span<const KeyRow> rows) {
  std::string out = "| key | default | range | meaning |\n|---|---|---|---|\n";
  for (const auto& r : rows) out += fmt::format("| {} | {} | {} | {} |\n", r.key, r.default_text, r.range, r.meaning);
  return out;
}

std::string toml_value(const ParamSpec& s, double si) {
  if (!std::isfinite(si)) return fmt::format("{}", si);
  const double v = si / s.to_si;
  // The fewest significant digits whose value reads back as si (v itself is not always the one: si / to_si
  // rounds too).
  for (int digits = 1; digits <= 17; ++digits) {
    const double candidate = parse(fmt::format("{:.{}g}", v, digits));
    if (candidate * s.to_si == si) return fmt::format("{}", candidate);
  }
  // No decimal rounding of v reads back exactly: step to a neighbouring double that does (if one does: not every
  // SI value is some double times to_si).
  double u = v;
  for (int k = 0; k < 8 && u * s.to_si != si; ++k) u = std::nextafter(u, (u * s.to_si < si) ? HUGE_VAL : -HUGE_VAL);
  return fmt::format("{}", u);
}
std::string toml_value(const ParamSpec&, long long v) { return fmt::format("{}", v); }
std::string toml_value(const ParamSpec&, bool v) { return v ? "true" : "false"; }

double option_value(const ParamSpec& spec, double value, std::string_view option) {
  if (!(value >= spec.min && value <= spec.max))
    throw std::invalid_argument(fmt::format("{}: {} is outside the valid range [{}, {}] of {} ({})", option, value,
                                            spec.min, spec.max, spec.key, spec.meaning));
  return value * spec.to_si;
}

long long option_integer(const ParamSpec& spec, std::string_view text, std::string_view option) {
  long long value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  const bool whole = error == std::errc{} && end == text.data() + text.size();
  if (!whole || !(static_cast<double>(value) >= spec.min && static_cast<double>(value) <= spec.max))
    throw std::invalid_argument(fmt::format("{}: '{}' is not an integer in the valid range [{:.0f}, {:.0f}] of {} ({})",
                                            option, text, spec.min, spec.max, spec.key, spec.meaning));
  return value;
}

}  // namespace aerobpm
