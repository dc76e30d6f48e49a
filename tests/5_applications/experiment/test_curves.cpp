// Curves over runs: mean, sd and t-based CI per episode and window, against hand computations.

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "rmdp/5_applications/experiment/curves.hpp"
#include "rmdp/5_applications/experiment/report_groups.hpp"

#include "report_fixture.hpp"

namespace fs = std::filesystem;
using namespace rmdp::test;

TEST_CASE("curves are the mean, sd and t-based CI over runs per episode and window", "[report]") {
  const Loaded l = load("report-curves");
  const auto groups = rmdp::experiment::group_runs(l.study);
  const auto curves = rmdp::experiment::all_curves(groups, {1, 3});
  std::ostringstream out;
  rmdp::experiment::write_curves_csv(out, l.study, curves);
  const std::vector<std::string> lines = lines_of(out.str());
  CHECK(lines[0] ==
        "domain,task,task.goal,part,algorithm,param.epsilon,measure,window,episode,n,mean,sd,"
        "ci95");
  // Task 0, Sarsa, episode 1: runs 2 and 6 -> mean 4, sd 2*sqrt(2), ci 12.7062 * 2.
  std::istringstream row(curve_row(lines, "grid,0,4,sarsa,sarsa,,discounted_return,1,1,"));
  std::string n, mean, sd, ci;
  std::getline(row, n, ',');
  std::getline(row, mean, ',');
  std::getline(row, sd, ',');
  std::getline(row, ci, ',');
  CHECK(n == "2");
  CHECK(mean == "4");
  CHECK(std::stod(sd) == Approx(2 * std::sqrt(2.0)));
  CHECK(std::stod(ci) == Approx(12.7062 * 2.0).epsilon(1e-5));
  // Window 3 at episode 0 (clipped to 0..1): run means 1.5 and 4.5.
  CHECK(curve_row(lines, "grid,0,4,sarsa,sarsa,,discounted_return,3,0,").rfind("2,3,", 0) == 0);
  // All tasks: the three finished Sarsa runs at episode 3: 4, 0, 1.
  CHECK(curve_row(lines, "grid,all,,sarsa,sarsa,,discounted_return,1,3,").rfind("3,", 0) == 0);
  std::istringstream all(curve_row(lines, "grid,all,,sarsa,sarsa,,discounted_return,1,3,"));
  std::getline(all, n, ',');
  std::getline(all, mean, ',');
  CHECK(std::stod(mean) == Approx(5.0 / 3));
  // Cumulative: 1+2+3 and 3+6+3 at episode 2.
  CHECK(curve_row(lines, "grid,0,4,sarsa,sarsa,,cumulative_discounted_return,1,2,")
            .rfind("2,9,", 0) == 0);
  // The cumulative and value curves are not smoothed.
  CHECK(curve_row(lines, "grid,0,4,sarsa,sarsa,,cumulative_discounted_return,3,0,")
            .rfind("(no row", 0) == 0);
  // Values only where evaluated: episodes 1 and 3 of task 1's reuse run.
  CHECK(curve_row(lines, "grid,1,12,reuse,s2l,,concrete_value,1,1,") == "1,0.5,,");
  CHECK(curve_row(lines, "grid,1,12,reuse,s2l,,concrete_value,1,3,") == "1,1.5,,");
  CHECK(curve_row(lines, "grid,1,12,reuse,s2l,,concrete_value,1,2,").rfind("(no row", 0) == 0);
  // Policy usage of S2L-RL: task 0's run followed a past policy in episodes 0 and 1.
  CHECK(curve_row(lines, "grid,0,4,reuse,s2l,,policy_past,1,1,") == "1,1,,");
  CHECK(curve_row(lines, "grid,0,4,reuse,s2l,,policy_abstract,1,2,") == "1,1,,");
  CHECK(curve_row(lines, "grid,0,4,sarsa,sarsa,,policy_past,1,1,").rfind("(no row", 0) == 0);
  // Swept points are told apart.
  CHECK(curve_row(lines, "grid,0,4,eps,sarsa,0.2,return,1,0,") == "1,4,,");
  fs::remove_all(l.dir);
}
