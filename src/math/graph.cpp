#include "slung/math/graph.hpp"

#include <algorithm>

namespace slung {

Eigen::MatrixXd incidence_matrix(const FormationGraph& g) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(g.n, static_cast<Eigen::Index>(g.edges.size()));
  for (std::size_t k = 0; k < g.edges.size(); ++k) {
    M(g.edges[k].first, static_cast<Eigen::Index>(k)) = 1.0;
    M(g.edges[k].second, static_cast<Eigen::Index>(k)) = -1.0;
  }
  return M;
}

Eigen::MatrixXd kron_i3(const Eigen::MatrixXd& M) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(3 * M.rows(), 3 * M.cols());
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j)
      D.block<3, 3>(3 * i, 3 * j) = M(i, j) * Eigen::Matrix3d::Identity();
  return D;
}

Eigen::MatrixXd laplacian(const FormationGraph& g) {
  const Eigen::MatrixXd M = incidence_matrix(g);
  return M * M.transpose();
}

bool is_connected(const FormationGraph& g) {
  if (g.n <= 1) return true;
  std::vector<char> seen(g.n, 0);
  std::vector<int> stack{0};
  seen[0] = 1;
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    for (const auto& [a, b] : g.edges) {
      const int w = a == v ? b : (b == v ? a : -1);
      if (w >= 0 && !seen[w]) seen[w] = 1, stack.push_back(w);
    }
  }
  return std::all_of(seen.begin(), seen.end(), [](char c) { return c != 0; });
}

FormationGraph ring_graph(int n) {
  FormationGraph g{n, {}};
  for (int i = 0; i < n; ++i)
    g.edges.emplace_back(std::min(i, (i + 1) % n), std::max(i, (i + 1) % n));
  if (n == 2) g.edges.pop_back();
  return g;
}

FormationGraph complete_graph(int n) {
  // For three vehicles: the cyclic orientation of the thesis' (7.16), links 1-2, 2-3, 3-1.
  if (n == 3) return FormationGraph{3, {{0, 1}, {1, 2}, {2, 0}}};
  FormationGraph g{n, {}};
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) g.edges.emplace_back(i, j);
  return g;
}

FormationGraph line_graph(int n) {
  FormationGraph g{n, {}};
  for (int i = 0; i + 1 < n; ++i) g.edges.emplace_back(i, i + 1);
  return g;
}

// (6.47)
Eigen::MatrixXd adjacency_matrix(const FormationGraph& g) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(g.n, g.n);
  for (const auto& [a, b] : g.edges) A(a, b) = A(b, a) = 1.0;
  return A;
}

// (6.48)
Eigen::MatrixXd degree_matrix(const FormationGraph& g) {
  return adjacency_matrix(g).rowwise().sum().asDiagonal();
}

std::string graph_from_adjacency(const std::vector<std::vector<int>>& adj, FormationGraph& g) {
  const int n = static_cast<int>(adj.size());
  g = FormationGraph{n, {}};
  for (int i = 0; i < n; ++i) {
    for (const int j : adj[static_cast<std::size_t>(i)]) {
      if (j < 0 || j >= n)
        return "vehicle " + std::to_string(i + 1) + " lists neighbour " + std::to_string(j + 1) +
               ", but there are " + std::to_string(n) + " vehicles";
      if (j == i) return "vehicle " + std::to_string(i + 1) + " lists itself as a neighbour";
      const auto& back = adj[static_cast<std::size_t>(j)];
      if (std::find(back.begin(), back.end(), i) == back.end())
        return "links are bidirectional: vehicle " + std::to_string(i + 1) + " lists " +
               std::to_string(j + 1) + " but vehicle " + std::to_string(j + 1) + " does not list " +
               std::to_string(i + 1);
      if (i < j && std::find(g.edges.begin(), g.edges.end(), std::make_pair(i, j)) == g.edges.end())
        g.edges.emplace_back(i, j);
    }
  }
  return {};
}

std::vector<std::vector<int>> neighbours(const FormationGraph& g) {
  std::vector<std::vector<int>> nb(static_cast<std::size_t>(g.n));
  for (const auto& [a, b] : g.edges) {
    nb[static_cast<std::size_t>(a)].push_back(b);
    nb[static_cast<std::size_t>(b)].push_back(a);
  }
  for (auto& v : nb) std::sort(v.begin(), v.end());
  return nb;
}

}  // namespace slung
