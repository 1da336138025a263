#pragma once
// What the harnesses share. An exception derived from std::exception is the parsers' way to refuse an input;
// anything else (a crash, a sanitizer report, a leak, a hang, another exception) is a finding, and so is a
// broken promise of a parser, which check() turns into an abort that libFuzzer reports with its input.
#include <cstdio>
#include <cstdlib>
#include <exception>

namespace aerobpm::fuzz {

// Runs f; an input it refuses is fine.
template <class F>
void refused_or_ok(F&& f) {
  try {
    f();
  } catch (const std::exception&) {
  }
}

inline void check(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz check failed: %s\n", what);
  std::abort();
}

}  // namespace aerobpm::fuzz
