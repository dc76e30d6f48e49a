// rmdp.Discrete: Gymnasium's Discrete space by duck typing (Gymnasium is not a dependency), with
// draws from rmdp's own generator so that sample() is reproducible from seed() on any platform.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "spaces.hpp"

namespace py = pybind11;

namespace rmdp::python {

Discrete::Discrete(std::int64_t n, std::int64_t start) : n_(n), start_(start) {
  if (n < 1) throw py::value_error("Discrete: n must be at least 1, got " + std::to_string(n));
}

void Discrete::seed(std::optional<std::uint64_t> seed) {
  rng_.seed(seed.value_or(Rng::default_seed));
}

std::int64_t Discrete::sample(const std::optional<py::array>& mask) {
  if (!mask) return start_ + static_cast<std::int64_t>(uniform_index(rng_, n_));
  if (mask->ndim() != 1 || mask->shape(0) != n_ || mask->dtype().kind() != 'b')
    throw py::value_error("Discrete.sample: the mask must be a bool array of shape (" +
                          std::to_string(n_) + ",)");
  const auto view = mask->unchecked<bool, 1>();
  std::vector<std::int64_t> allowed;
  for (std::int64_t i = 0; i < n_; ++i)
    if (view(i)) allowed.push_back(i);
  if (allowed.empty()) return start_;  // Gymnasium's answer when the mask allows nothing
  return start_ + allowed[uniform_index(rng_, allowed.size())];
}

bool Discrete::contains(py::handle x) const {
  if (py::isinstance<py::bool_>(x)) return false;
  std::int64_t value = 0;
  if (py::isinstance<py::int_>(x)) {
    value = x.cast<std::int64_t>();
  } else if (py::hasattr(x, "dtype") && py::hasattr(x, "ndim")) {
    // A numpy integer scalar or a 0-d integer array (not a bool, float or larger array).
    const char kind = x.attr("dtype").attr("kind").cast<std::string>().front();
    if (x.attr("ndim").cast<int>() != 0 || (kind != 'i' && kind != 'u')) return false;
    const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(x.ptr()));
    if (!index) {
      PyErr_Clear();
      return false;
    }
    value = index.cast<std::int64_t>();
  } else {
    return false;
  }
  return start_ <= value && value < start_ + n_;
}

void bind_spaces(py::module_& m) {
  py::class_<Discrete>(m, "Discrete",
                       "The integers start .. start + n - 1, as Gymnasium's spaces.Discrete "
                       "describes them (duck-typed: n, start, shape, dtype, sample, contains, "
                       "seed).")
      .def(py::init<std::int64_t, std::int64_t>(), py::arg("n"), py::arg("start") = 0)
      .def_property_readonly("n", &Discrete::n)
      .def_property_readonly("start", &Discrete::start)
      .def_property_readonly("shape", [](const Discrete&) { return py::tuple(); })
      .def_property_readonly("dtype", [](const Discrete&) { return py::dtype::of<std::int64_t>(); })
      .def("seed", &Discrete::seed, py::arg("seed") = py::none(),
           "Reseeds sample()'s generator (MT19937-64; None: its default seed).")
      .def("sample", &Discrete::sample, py::arg("mask") = py::none(),
           "A uniform element; with a bool mask of shape (n,), a uniform element it allows "
           "(start when it allows none, as Gymnasium).")
      .def("contains", &Discrete::contains, py::arg("x"))
      .def("__contains__", &Discrete::contains)
      .def("__eq__",
           [](const Discrete& a, py::handle b) {
             if (!py::isinstance<Discrete>(b)) return false;
             const Discrete& other = b.cast<const Discrete&>();
             return a.n() == other.n() && a.start() == other.start();
           })
      .def("__repr__", [](const Discrete& d) {
        return "Discrete(" + std::to_string(d.n()) +
               (d.start() == 0 ? std::string() : ", start=" + std::to_string(d.start())) + ")";
      });
}

}  // namespace rmdp::python
