#pragma once
// Small helpers shared by test programs (header only; every test gets RMDP_SOURCE_DIR).

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "rmdp/1_model/model/vocabulary.hpp"

namespace rmdp::test {

/// The largest |a[i] - b[i]|; the test fails (REQUIRE) when the sizes differ.
inline double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

/// The whole file; the test fails (REQUIRE) when it cannot be opened.
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in.good());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// `p(c1,c2)` from the vocabulary's names (not through Vocabulary::to_string, whose format is not
/// what the tests are about).
inline std::string atom_text(const model::Vocabulary& vocabulary, const model::Atom& atom) {
  std::string out = vocabulary.predicate(atom.predicate).name;
  if (!atom.arguments.empty()) {
    out += '(';
    for (std::size_t i = 0; i < atom.arguments.size(); ++i) {
      if (i > 0) out += ',';
      out += vocabulary.constant(atom.arguments[i]).name;
    }
    out += ')';
  }
  return out;
}

/// Runs `f`, expects it to throw E (the test fails otherwise) and returns the exception.
template <class E, class F>
E expect_throw(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e;
  }
  FAIL("expected exception was not thrown");
  throw std::logic_error("unreachable");
}

}  // namespace rmdp::test
