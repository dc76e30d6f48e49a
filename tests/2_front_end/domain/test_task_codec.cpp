// encode/decode: every shipped domain and its default task come back field for field and
// transition for transition; bytes the encoder did not produce are refused.

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <string>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/domain/task_codec.hpp"
#include "support/domain_text.hpp"
#include "task_dump.hpp"

using namespace rmdp;

namespace {

std::vector<std::filesystem::path> shipped_domains() {
  std::vector<std::filesystem::path> out;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(RMDP_SOURCE_DIR) + "/domains"))
    if (entry.path().extension() == ".rmdp") out.push_back(entry.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("a compiled task survives encode and decode on every shipped domain", "[domain][codec]") {
  auto paths = shipped_domains();
  REQUIRE(paths.size() >= 3);
  paths.push_back(test::write_domain("codec", test::corridor_domain()));
  // Several supertypes, one of them declared after its subtype.
  paths.push_back(test::write_domain("codec-lift", R"(domain lift;
type place; type landing < cell, level; type cell < place; type level < place;
constants { c1 : cell; l1, l2 : landing; top : level; }
fluent at(place);
action ride(level);
action ride(To: level) { pre {| at(F), F \== To |}; outcome 1 { add at(To); del at(F); } }
goal {| at(top) |};
initial { 1: at(c1); }
)"));
  // Number and count parameters (their kinds and values travel with the domain).
  paths.push_back(test::write_domain("codec-slippery", R"(domain slippery;
type cell;
parameter n : count = 3;
parameter slip : number = 0.25;
constants { c1..c{n} : cell; }
fluent at(cell);
action right;
action right { pre {| at(c1) |} outcome 1 - slip { add at(c2); del at(c1); } outcome slip { } }
reward slip when {| at(c2) |};
goal {| param(n, N), N > 2, at(c2) |};
initial { 1: at(c1); }
)"));
  for (const auto& path : paths) {
    INFO(path.string());
    const domain::Domain d = domain::load_domain(path.string());
    const domain::CompiledTask t = domain::compile(d);
    const std::string bytes = domain::encode(d, t);
    const domain::DomainTask back = domain::decode(bytes);
    CHECK(test::dump(back.domain) == test::dump(d));
    CHECK(test::dump(back.task) == test::dump(t));
    CHECK(back.task.statistics.seconds == t.statistics.seconds);
    // One vocabulary, shared by the domain and the model, as the compiler leaves it.
    CHECK(&back.task.model.vocabulary() == back.domain.vocabulary.get());
  }
  // A precondition that holds its parameters' guards (set by the PPDDL lowering) travels too.
  const domain::Domain d =
      domain::load_domain(test::write_domain("codec-guarded", test::corridor_domain()).string());
  domain::Domain guarded = d;
  for (domain::ActionSchema& a : guarded.actions) a.guarded = true;
  REQUIRE(test::dump(guarded) != test::dump(d));
  CHECK(test::dump(domain::decode(domain::encode(guarded, domain::compile(d))).domain) ==
        test::dump(guarded));
}

TEST_CASE("decode refuses bytes cut short or followed by more", "[domain][codec]") {
  const domain::Domain d =
      domain::load_domain(test::write_domain("codec-cut", test::corridor_domain()).string());
  const std::string bytes = domain::encode(d, domain::compile(d));
  for (const std::size_t cut : {std::size_t{0}, std::size_t{5}, bytes.size() / 2, bytes.size() - 1})
    CHECK_THROWS_AS(domain::decode(std::string_view(bytes).substr(0, cut)), rmdp::Error);
  CHECK_THROWS_AS(domain::decode(bytes + "x"), rmdp::Error);
  // A count far beyond the input is refused before anything is allocated.
  std::string huge = bytes;
  for (int i = 0; i < 8; ++i) huge[static_cast<std::size_t>(i)] = '\xff';
  CHECK_THROWS_AS(domain::decode(huge), rmdp::Error);
}
