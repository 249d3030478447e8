#include "fesctl/ident/order_selection.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace fesctl::ident {

void OrderSearch::validate() const {
  if (candidates.empty()) throw std::invalid_argument("order search: no candidate orders");
  for (const auto& c : candidates) c.validate(structure);
  if (!(parsimony_percent >= 0.0 && parsimony_percent < 100.0)) {
    throw std::invalid_argument(
        fmt::format("order search: parsimony_percent must be in [0, 100), got {}", parsimony_percent));
  }
  pem.validate();
  validation.validate();
}

OrderComparison compare_orders(const Dataset& est_data, const Dataset& val_data,
                               const OrderSearch& search) {
  search.validate();
  std::vector<RankedCandidate> all;
  std::string last_error;
  for (const ModelOrders& o : search.candidates) {
    try {
      RankedCandidate c;
      c.orders = o;
      c.estimate = estimate(est_data, search.structure, o, search.pem);
      c.parameters = static_cast<int>(c.estimate.theta.size());
      c.aic = c.estimate.aic();
      c.validation = validate(c.estimate.model, val_data, search.validation, startup_samples(o));
      all.push_back(std::move(c));
    } catch (const std::invalid_argument& e) {
      last_error = e.what();
    }
  }
  if (all.empty()) {
    throw std::invalid_argument(fmt::format("order search: no candidate could be estimated ({})", last_error));
  }
  if (search.rank_by == RankBy::aic) {
    std::stable_sort(all.begin(), all.end(),
                     [](const RankedCandidate& a, const RankedCandidate& b) { return a.aic < b.aic; });
    return OrderComparison{std::move(all)};
  }
  const bool by_prediction = search.rank_by == RankBy::prediction_fit;
  auto fit = [by_prediction](const RankedCandidate& c) {
    return by_prediction ? c.validation.prediction_fit_percent : c.validation.fit_percent;
  };
  double best = fit(all.front());
  for (const auto& c : all) best = std::max(best, fit(c));
  const double cut = best - search.parsimony_percent;
  std::stable_sort(all.begin(), all.end(), [cut, &fit](const RankedCandidate& a, const RankedCandidate& b) {
    const bool ga = fit(a) >= cut;
    const bool gb = fit(b) >= cut;
    if (ga != gb) return ga;
    if (ga && a.parameters != b.parameters) return a.parameters < b.parameters;
    return fit(a) > fit(b);
  });
  return OrderComparison{std::move(all)};
}

std::vector<ModelOrders> order_grid(ModelStructure s, const ModelOrders& base, int max_dyn, int max_nb) {
  if (max_dyn < 1) throw std::invalid_argument(fmt::format("order grid: max dynamic degree must be >= 1, got {}", max_dyn));
  if (max_nb < 0) throw std::invalid_argument(fmt::format("order grid: max nb must be >= 0, got {}", max_nb));
  std::vector<ModelOrders> out;
  for (int n = 1; n <= max_dyn; ++n) {
    for (int nb = 0; nb <= max_nb; ++nb) {
      ModelOrders o = base;
      o.nb = nb;
      if (s == ModelStructure::arx || s == ModelStructure::armax) o.na = n; else o.nf = n;
      out.push_back(o);
    }
  }
  return out;
}

}  // namespace fesctl::ident
