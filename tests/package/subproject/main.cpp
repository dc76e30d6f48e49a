// Uses rmdp::learn built as a subproject: a Q function written and read back through its flat
// storage and its matrix view. Prints "subproject ok" and returns 0 when that worked, 1 otherwise.
#include <iostream>

#include <rmdp/4_learning/learn/q_function.hpp>
#include <rmdp/4_learning/learn/q_matrix.hpp>

int main() {
  rmdp::learn::QFunction q(3, 2, 0.5);
  q(1, 1) = 2.0;
  const bool ok = q.num_entries() == 6 && q(0, 0) == 0.5 &&
                  rmdp::learn::matrix(q).maxCoeff() == 2.0 && q.row(1)[1] == 2.0;
  std::cout << (ok ? "subproject ok" : "subproject FAILED") << " entries=" << q.num_entries()
            << " max_q=" << rmdp::learn::matrix(q).maxCoeff() << '\n';
  return ok ? 0 : 1;
}
