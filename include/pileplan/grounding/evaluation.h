// Comparing a support hypothesis with ground truth (paper Sec. V-A, eq. 6).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/support_graph.h"

namespace pileplan::grounding {

// {"support": [["table", "box_1"], ...], "why": "..."}: pairs of (supporter, supported).
struct GroundTruth {
  std::vector<std::pair<std::string, std::string>> support;
  std::string why;  // optional: why this truth is right
  std::string source;
};

GroundTruth parse_ground_truth(const std::string& json_text, const std::string& source);
GroundTruth load_ground_truth(const std::string& path);
// The document parse_ground_truth reads: "why" (when set), then one pair a line.
std::string ground_truth_to_json(const GroundTruth& truth);

// The truth as a graph over the scene's objects (vertices in scene order). Throws
// pileplan::Error naming the field (support[i][j]) for an id that is not in the scene.
SupportGraph truth_graph(const GroundTruth& truth, const Scene& scene);

struct Evaluation {
  int true_positives = 0;
  int hypothesis_edges = 0;
  int truth_edges = 0;
  // |E_GT ∩ E_Hyp| / |E_Hyp| (1 when the hypothesis is empty: it claims nothing wrong)
  double precision = 1;
  // |E_GT ∩ E_Hyp| / |E_GT| (1 when the truth is empty)
  double recall = 1;
  // The edges that differ, as (from, to) vertex indices sorted: of the reduced truth that the
  // hypothesis lacks, and of the hypothesis that the reduced truth lacks.
  std::vector<std::pair<int, int>> missed, false_positives;
};

// The truth transitively reduced as the paper compares with it, over clusters of mutual
// support: a tent's two boards hold each other up and both rest on the table, and a plain
// reduction would keep only one of table -> board depending on the order it meets the edges.
// Edges inside a cluster, and every edge joining two clusters that no third one joins, stay.
SupportGraph reduced_truth(const SupportGraph& truth);

// Compares the hypothesis as extracted (direct relations, labels ignored) with reduced_truth,
// as the paper does. Both graphs must have the same vertices.
Evaluation evaluate(const SupportGraph& hypothesis, const SupportGraph& truth);

}  // namespace pileplan::grounding
