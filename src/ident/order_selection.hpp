#pragma once
// Comparison and ranking of candidate model orders on a validation record (Schauer et al.
// 2002 §4.1: deg F = 1, 2, 3 all described the data well, so the simplest was kept; Schauer
// thesis §6.3.3: "a range of model orders can be tested and models compared and validated").
//
// Ranking (rank_by = prediction_fit, the default): candidates whose k-step prediction fit
// on the validation record (k = validation.prediction_horizon) is within parsimony_percent
// of the best form the leading group, ordered by parameter count (fewest first), then by
// fit; the other candidates follow by fit. rank 0 is the recommended model. The k-step fit
// is used because the simulation fit of a slow plant under coloured noise scatters by
// more than the differences between adequate orders; simulation_fit ranks the same way by
// the simulation fit, aic by Akaike's criterion on the estimation data (lowest first).
#include <vector>

#include "fesctl/ident/dataset.hpp"
#include "fesctl/ident/estimate.hpp"
#include "fesctl/ident/pem.hpp"
#include "fesctl/ident/validation.hpp"

namespace fesctl::ident {

enum class RankBy { prediction_fit, simulation_fit, aic };

struct OrderSearch {
  ModelStructure structure = ModelStructure::arx;
  RankBy rank_by = RankBy::prediction_fit;
  std::vector<ModelOrders> candidates;
  PemOptions pem;
  ValidationOptions validation;
  double parsimony_percent = 0.5;
  void validate() const;
};

struct RankedCandidate {
  ModelOrders orders;
  Estimate estimate;
  ValidationReport validation;
  int parameters = 0;
  double aic = 0.0;  ///< on the estimation data
};

struct OrderComparison {
  std::vector<RankedCandidate> ranked;  ///< best first
};

/// Estimates every candidate on estimation and validates it on validation. A candidate
/// whose estimation throws (too few samples for its order) is left out; throws when none
/// can be estimated.
OrderComparison compare_orders(const Dataset& estimation, const Dataset& validation,
                               const OrderSearch& search);

/// Candidate grid: the dynamic degree (na for arx/armax, nf for oe/bj) from 1 to
/// max_dynamic_degree, nb from 0 to max_nb, the other orders and nk taken from base.
std::vector<ModelOrders> order_grid(ModelStructure structure, const ModelOrders& base,
                                    int max_dynamic_degree, int max_nb);

}  // namespace fesctl::ident
