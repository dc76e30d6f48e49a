#pragma once
// numpy arrays over the library's own storage, read-only, each keeping the Python object that owns
// the storage alive (its `base`), so that no array outlives what it shows and nothing is copied.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <span>

namespace rmdp::python {

/// Marks `array` read-only: the library's models and tables are immutable to Python.
inline pybind11::array& make_readonly(pybind11::array& array) {
  pybind11::detail::array_proxy(array.ptr())->flags &=
      ~pybind11::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

/// A read-only 1-D array of `values`, whose storage `owner` keeps alive.
template <class T>
pybind11::array readonly_view(std::span<const T> values, pybind11::handle owner) {
  pybind11::array array(pybind11::dtype::of<T>(), {static_cast<pybind11::ssize_t>(values.size())},
                        {static_cast<pybind11::ssize_t>(sizeof(T))}, values.data(), owner);
  return make_readonly(array);
}

/// A read-only 1-D array of `count` values of `dtype`, `stride` bytes apart from `first` (one
/// member of an array of structs).
inline pybind11::array readonly_strided_view(const pybind11::dtype& dtype, const void* first,
                                             std::size_t count, std::size_t stride,
                                             pybind11::handle owner) {
  pybind11::array array(dtype, {static_cast<pybind11::ssize_t>(count)},
                        {static_cast<pybind11::ssize_t>(stride)}, first, owner);
  return make_readonly(array);
}

/// A read-only 1-D bool array over bytes that hold 0 or 1 (numpy's bool is one such byte).
inline pybind11::array readonly_flags(std::span<const std::uint8_t> flags, pybind11::handle owner) {
  return readonly_strided_view(pybind11::dtype("bool"), flags.data(), flags.size(), 1, owner);
}

}  // namespace rmdp::python
