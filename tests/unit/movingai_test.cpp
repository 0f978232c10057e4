// Reproduces the optimal lengths of the Moving AI benchmark scenarios on every row shipped
// in tests/data/movingai/ (a sample of each map's rows, spread over all buckets so long
// queries are included; tests/data/movingai/README.md). Missing data is a failure: a
// clone of the repository holds it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "usv/planner/grid_search.hpp"
#include "usv/planner/movingai.hpp"

using namespace usv::planner;

namespace {

class MovingAi : public ::testing::TestWithParam<std::string> {};

TEST_P(MovingAi, OptimalLengthsOnSampledRows) {
  const std::filesystem::path dir(USV_MOVINGAI_DIR);
  const std::string map_file = (dir / GetParam()).string();
  ASSERT_TRUE(std::filesystem::exists(map_file)) << "benchmark map missing: " << map_file;
  ASSERT_TRUE(std::filesystem::exists(map_file + ".scen")) << "benchmark scenarios missing: " << map_file << ".scen";
  const OccupancyGrid grid = loadMovingAiMap(map_file);
  const std::vector<MovingAiQuery> queries = loadMovingAiScenarios(map_file + ".scen");
  ASSERT_FALSE(queries.empty());
  EXPECT_EQ(queries.front().map_width, grid.width());
  EXPECT_EQ(queries.front().map_height, grid.height());

  GridSearch search(grid);
  SearchResult result;  // reused across queries
  for (std::size_t row = 0; row < queries.size(); ++row) {
    const MovingAiQuery& q = queries[row];
    for (SearchAlgorithm a : {SearchAlgorithm::kAStar, SearchAlgorithm::kJumpPoint}) {
      for (Heuristic h : {Heuristic::kEuclidean, Heuristic::kOctile}) {
        SearchOptions o;
        o.algorithm = a;
        o.heuristic = h;
        search.search(q.start, q.goal, o, result);
        ASSERT_EQ(result.status, SearchStatus::kFound) << GetParam() << " row " << row + 2;
        const double tolerance = 1e-5 * std::max(1.0, q.optimal_length);
        EXPECT_NEAR(result.cost_cells, q.optimal_length, tolerance)
            << GetParam() << " row " << row + 2 << (a == SearchAlgorithm::kAStar ? " A*" : " JPS");
        // The returned cells must realise the reported cost.
        double walked = 0.0;
        for (std::size_t k = 1; k < result.cells.size(); ++k) {
          const int dx = std::abs(result.cells[k].x - result.cells[k - 1].x);
          const int dy = std::abs(result.cells[k].y - result.cells[k - 1].y);
          walked += (dx + dy == 2) ? std::sqrt(2.0) : 1.0;
        }
        EXPECT_NEAR(walked, result.cost_cells, 1e-6);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Maps, MovingAi,
                         ::testing::Values("8room_000.map", "AcrosstheCape.map", "Berlin_0_512.map", "arena2.map",
                                           "maze512-1-0.map", "random512-10-0.map"),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string name = param_info.param.substr(0, param_info.param.find('.'));
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

}  // namespace
