// rmdp::kb symbols: interned atoms and the flat ground atoms of the fast state path.
#pragma once

#include <compare>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace rmdp::kb {

namespace detail {
struct SymbolAccess;  // the engine's way to make a Symbol from a Prolog atom
}  // namespace detail

// An interned Prolog atom.  Cheap to copy/compare/hash; valid for the
// lifetime of the engine (the engine keeps it registered with atom-GC).
class Symbol {
 public:
  constexpr Symbol() = default;
  [[nodiscard]] constexpr std::uintptr_t handle() const noexcept { return h_; }
  friend constexpr bool operator==(Symbol, Symbol) = default;
  friend constexpr auto operator<=>(Symbol, Symbol) = default;

 private:
  friend struct detail::SymbolAccess;
  friend class Constant;
  constexpr explicit Symbol(std::uintptr_t h) : h_(h) {}
  std::uintptr_t h_ = 0;
};

// Argument of a ground atom: a symbol or a (64-bit) integer.
class Constant {
 public:
  constexpr Constant() = default;
  constexpr Constant(Symbol s)
      : kind_(Kind::symbol), bits_(s.handle()) {}  // NOLINT: implicit by design
  static constexpr Constant integer(std::int64_t v) {
    Constant c;
    c.kind_ = Kind::integer;
    c.bits_ = static_cast<std::uint64_t>(v);
    return c;
  }
  [[nodiscard]] constexpr bool is_symbol() const noexcept { return kind_ == Kind::symbol; }
  [[nodiscard]] constexpr bool is_integer() const noexcept { return kind_ == Kind::integer; }
  [[nodiscard]] constexpr Symbol symbol() const noexcept {
    return is_symbol() ? Symbol(static_cast<std::uintptr_t>(bits_)) : Symbol();
  }
  [[nodiscard]] constexpr std::int64_t as_integer() const noexcept {
    return static_cast<std::int64_t>(bits_);
  }
  friend constexpr bool operator==(const Constant& a, const Constant& b) noexcept {
    return a.kind_ == b.kind_ && a.bits_ == b.bits_;
  }

 private:
  enum class Kind : std::uint8_t { symbol, integer };
  Kind kind_ = Kind::integer;
  std::uint64_t bits_ = 0;
};

// A ground, flat atom such as at(c17) or adjacent(c1, c2) or pos(3, 4).
struct GroundAtom {
  Symbol predicate;
  std::vector<Constant> args;
  friend bool operator==(const GroundAtom&, const GroundAtom&) = default;
};

}  // namespace rmdp::kb

template <>
struct std::hash<rmdp::kb::Symbol> {
  std::size_t operator()(rmdp::kb::Symbol s) const noexcept {
    return std::hash<std::uintptr_t>{}(s.handle());
  }
};
