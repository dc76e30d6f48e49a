#pragma once
// Fusion adaptation of the X3 syntax tree (the leaves Ident, Number, String and Prolog are filled
// by semantic actions and need none).

#include <boost/fusion/include/adapt_struct.hpp>

#include "ast.hpp"

BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::Domain, name)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::Include, path)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::TypeDecl, name, supertypes)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::ConstItem, first, last)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::ConstGroup, items, type)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::Constants, groups)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::Signature, name, argument_types)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::PredDecl, kind, signatures)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::Observe, predicates)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::GroundAtom, predicate, arguments)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::FactsBlock, atoms)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::FactsInclude, path)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::KbBlock, code)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::KbInclude, path)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::Constraint, name, goal)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::Param, variable, type)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::Atom, predicate, arguments)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::EffectLine, add, atoms)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::RewardStmt, value)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::WhenStmt, condition, effects)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::ForallStmt, variables, effects)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::Branch, probability, effects)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::ProbStmt, branches)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::Outcome, probability, statements)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::ActionDef, name, parameters, precondition,
                          effects)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::RewardWhen, value, condition)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::RewardOn, value, action, condition)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::Goal, terminal, condition)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::InitUniform, templates, where)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::WeightedState, probability, atoms)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::InitExplicit, states)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::Discount, value)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::Horizon, value)
BOOST_FUSION_ADAPT_STRUCT(rmdp::dsl::detail::x3ast::Parameter, name, type, default_value)
