// Communication / formation graphs of the cooperative controllers (Chapters 6 and 7): vertices
// are vehicles 0..n-1, edges bidirectional links given an orientation (head, tail).
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace slung {

// Undirected UAV graph with an orientation: edge k = (head, tail), vertices 0..n-1.
struct FormationGraph {
  int n = 0;
  std::vector<std::pair<int, int>> edges;
};

// (7.4) incidence matrix M (n x E): +1 at the head, -1 at the tail of each edge.
Eigen::MatrixXd incidence_matrix(const FormationGraph& g);
// D = M (x) I3 (3n x 3E), the Kronecker product of (7.5).
Eigen::MatrixXd kron_i3(const Eigen::MatrixXd& M);
// Graph Laplacian L = M M^T.
Eigen::MatrixXd laplacian(const FormationGraph& g);
// True when every vertex can be reached from vertex 0.
bool is_connected(const FormationGraph& g);
// Ring 0-1-...-(n-1)-0 and complete graph, edges oriented head = lower index.
FormationGraph ring_graph(int n);
FormationGraph complete_graph(int n);

// Line 0-1-...-(n-1).
FormationGraph line_graph(int n);
// (6.47) adjacency matrix A and (6.48) degree matrix D; laplacian() = D - A.
Eigen::MatrixXd adjacency_matrix(const FormationGraph& g);
Eigen::MatrixXd degree_matrix(const FormationGraph& g);
// Graph from a per-vertex adjacency list (0-based neighbours). An empty string when it is
// valid; otherwise why not (self loop, vertex out of range, a link listed one way only).
std::string graph_from_adjacency(const std::vector<std::vector<int>>& adj, FormationGraph& g);
// Neighbours of each vertex (sorted), from the edges.
std::vector<std::vector<int>> neighbours(const FormationGraph& g);

}  // namespace slung
