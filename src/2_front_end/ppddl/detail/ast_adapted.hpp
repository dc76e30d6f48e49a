#pragma once
// Fusion adaptation of the X3 tree (the leaf Token is filled by a semantic action).

#include <boost/fusion/include/adapt_struct.hpp>

#include "ast.hpp"

BOOST_FUSION_ADAPT_STRUCT(rmdp::ppddl::detail::x3ast::List, items)
