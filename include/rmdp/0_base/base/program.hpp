#pragma once
// Running an external program (gnuplot, sbatch) without a shell, so that no path or argument is
// ever parsed as a command, with its output and messages captured.

#include <optional>
#include <string>
#include <vector>

namespace rmdp {

struct ProgramOutput {
  int status = 0;        ///< the exit status; 128 + N when killed by signal N
  std::string output;    ///< everything it wrote to its standard output
  std::string messages;  ///< everything it wrote to its standard error
};

/// Runs argv[0], found on PATH, with argv (no shell), standard input /dev/null, standard output
/// and standard error captured. std::nullopt when the program cannot be started.
std::optional<ProgramOutput> run_program(const std::vector<std::string>& argv);

}  // namespace rmdp
