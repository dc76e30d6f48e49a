#pragma once
// The text of a syntax tree as an rmdp DSL file: print(file) parses back (parse_text) to the same
// tree up to locations. It is how a tree that did not come from a .rmdp file (a lowered PPDDL
// domain) becomes one, and how `rmdp translate` normalises a .rmdp file.
//
// What the text keeps and what it does not:
//  - numbers keep their spelling (`0.80` stays `0.80`); a number without spelling is written in the
//    shortest form that reads back to the same double;
//  - Prolog text is copied verbatim between `{|` and `|}`, so its layout and comments remain;
//  - a resolved `facts include` / `kb include` (parse_file) is written inline, its atoms or its
//    text in the item: the result stands alone. An unresolved one (parse_text) stays an include;
//  - comments and blank lines outside Prolog blocks are not in the tree, so not in the text;
//  - the layout is fixed: two-space indentation, one item per line group.

#include <string>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/dsl/ast.hpp"

namespace rmdp::dsl {

/// The DSL text of `file`. Throws rmdp::Error when the tree has no DSL text: Prolog text holding
/// `|}` (which would end its block), a number that is not finite, an empty list where the grammar
/// needs an element (a `forall` without variables, a `probabilistic` without branches; an `add`
/// without atoms is skipped instead: it means nothing), an action with
/// neither outcomes nor an outcome generator.
std::string print(const ast::File& file);

}  // namespace rmdp::dsl
