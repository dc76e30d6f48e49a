// Value conversion between Prolog terms and rmdp::kb::Value.  See conversion.hpp.
#include "conversion.hpp"

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "diagnostics.hpp"
#include "prolog_guards.hpp"
#include "terms.hpp"

namespace rmdp::kb::detail {

// One recursive function per direction, with every case inline: a deep term costs one C++ frame
// per level, which kMaxValueDepth is sized for (and an error unwinds no more frames than that).
Value value_of(term_t t, int depth) {
  if (depth > kMaxValueDepth)
    throw QueryError(
        ErrorKind::runtime,
        one_diag(ErrorKind::runtime, "a result term is nested more than " +
                                         std::to_string(kMaxValueDepth) + " levels deep"));
  switch (PL_term_type(t)) {
    case PL_VARIABLE:
      return Value{};
    case PL_INTEGER: {
      int64_t v = 0;
      if (!PL_get_int64(t, &v))
        throw QueryError(
            ErrorKind::runtime,
            one_diag(ErrorKind::runtime, "integer does not fit in 64 bits: " + writeq_of(t)));
      return Value::integer(v);
    }
    case PL_FLOAT: {
      double v = 0;
      check(PL_get_float(t, &v), "PL_get_float");
      return Value::floating(v);
    }
    case PL_ATOM:
      return Value::atom(text_of(t));
    case PL_NIL:
      return Value::list({});
    case PL_STRING:
      return Value::string(text_of(t));
    case PL_LIST_PAIR: {
      term_t tail = PL_new_term_ref();
      size_t len = 0;
      if (PL_skip_list(t, tail, &len) == PL_LIST) {
        std::vector<Value> elems;
        elems.reserve(len);
        for_each_element(t, [&](term_t h) { elems.push_back(value_of(h, depth + 1)); });
        return Value::list(std::move(elems));
      }
      [[fallthrough]];  // partial list: '[|]'(H, T)
    }
    case PL_TERM: {
      atom_t name = 0;
      size_t arity = 0;
      check(PL_get_compound_name_arity(t, &name, &arity), "PL_get_compound_name_arity");
      std::string fname;
      {
        StringsMark mark;
        size_t len = 0;
        char* s = nullptr;
        check(PL_atom_mbchars(name, &len, &s, REP_UTF8 | BUF_DISCARDABLE), "PL_atom_mbchars");
        fname.assign(s, len);
      }
      std::vector<Value> args;
      args.reserve(arity);
      term_t a = PL_new_term_ref();
      for (size_t i = 1; i <= arity; ++i) {
        check(PL_get_arg(i, t, a), "PL_get_arg");
        args.push_back(value_of(a, depth + 1));
      }
      return Value::compound(std::move(fname), std::move(args));
    }
    default:  // rationals, blobs, dicts: give their printed form
      return Value::string(writeq_of(t));
  }
}

void put_value(term_t t, const Value& v, int depth) {
  if (depth > kMaxValueDepth) throw std::invalid_argument("rmdp::kb: value nested too deeply");
  switch (v.kind()) {
    case Value::Kind::variable:
      PL_put_variable(t);
      return;
    case Value::Kind::integer:
      check(PL_put_int64(t, v.as_integer()), "PL_put_int64");
      return;
    case Value::Kind::floating:
      check(PL_put_float(t, v.as_floating()), "PL_put_float");
      return;
    case Value::Kind::atom:
      put_text(t, v.name(), PL_ATOM);
      return;
    case Value::Kind::string:
      put_text(t, v.name(), PL_STRING);
      return;
    case Value::Kind::list: {
      term_t h = PL_new_term_ref();
      PL_put_nil(t);
      auto elems = v.args();
      for (auto it = elems.rbegin(); it != elems.rend(); ++it) {
        put_value(h, *it, depth + 1);
        check(PL_cons_list(t, h, t), "PL_cons_list");
      }
      return;
    }
    case Value::Kind::compound: {
      auto args = v.args();
      if (args.empty()) {  // zero-argument compound: pass as the atom
        put_text(t, v.name(), PL_ATOM);
        return;
      }
      term_t av = PL_new_term_refs(static_cast<int>(args.size()));
      for (size_t i = 0; i < args.size(); ++i) put_value(av + i, args[i], depth + 1);
      atom_t a = PL_new_atom_mbchars(REP_UTF8, v.name().size(), v.name().data());
      const int ok = PL_cons_functor_v(t, PL_new_functor(a, args.size()), av);
      PL_unregister_atom(a);
      check(ok, "PL_cons_functor_v");
      return;
    }
  }
}

Solutions rows_of(term_t names, term_t rows) {
  Solutions out;
  for_each_element(names, [&](term_t n) { out.variables.push_back(text_of(n)); });
  for_each_element(rows, [&](term_t row) {
    std::vector<Value> r;
    r.reserve(out.variables.size());
    for_each_element(row, [&](term_t v) { r.push_back(value_of(v, 0)); });
    out.rows.push_back(std::move(r));
  });
  return out;
}

}  // namespace rmdp::kb::detail
