#include "fesctl/ident/identify.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace fesctl::ident {

void IdentifyOptions::validate() const {
  if (!(transient_s >= 0.0)) {
    throw std::invalid_argument(fmt::format("identify: transient_s must be >= 0, got {}", transient_s));
  }
  if (!(validation_fraction >= 0.0 && validation_fraction < 1.0)) {
    throw std::invalid_argument(
        fmt::format("identify: validation_fraction must be in [0, 1), got {}", validation_fraction));
  }
  delay.validate();
  pem.validate();
  validation.validate();
}

namespace {
struct Prepared {
  Dataset est;
  Dataset val;
  Trend tu, ty;
  int nk = 0;
  std::optional<DelayEstimate> delay;
};

// A signal that never changes carries no information about the plant: any model "fits".
void require_variation(const std::vector<double>& x, const SignalInfo& info, const char* role) {
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  const double scale = std::max(std::abs(*lo), std::abs(*hi));
  if (!(*hi - *lo > 1e-12 * scale)) {
    throw std::invalid_argument(fmt::format(
        "{} '{}' is constant ({}) over the data: no excitation, nothing to identify", role, info.name, *lo));
  }
}

Prepared prepare(const Dataset& data, const IdentifyOptions& o, double fraction) {
  o.validate();
  const Dataset cut = o.transient_s > 0.0 ? data.without_transient(o.transient_s) : data;
  require_variation(cut.u(), cut.input(), "input");
  require_variation(cut.y(), cut.output(), "output");
  const DetrendedDataset pre = detrend(cut, o.detrend);
  Prepared p{pre.data, pre.data, pre.input_trend, pre.output_trend, o.orders.nk, std::nullopt};
  if (fraction > 0.0) {
    auto parts = pre.data.split(fraction);
    p.est = std::move(parts.first);
    p.val = std::move(parts.second);
  }
  if (o.auto_delay) {
    p.delay = estimate_delay(p.est, o.delay);
    p.nk = p.delay->nk;
  }
  return p;
}
}  // namespace

Identification identify(const Dataset& data, const IdentifyOptions& o) {
  const Prepared p = prepare(data, o, o.validation_fraction);
  ModelOrders orders = o.orders;
  orders.nk = p.nk;
  Estimate est = estimate(p.est, o.structure, orders, o.pem);
  if (o.pem.fixed_D) orders.nd = est.model.D.size() - 1;
  ValidationReport rep = validate(est.model, p.val, o.validation, startup_samples(orders));
  return Identification{std::move(est), std::move(rep), o.validation_fraction > 0.0, orders, p.delay,
                        p.tu, p.ty, p.est, p.val};
}

OrderIdentification identify_orders(const Dataset& data, const IdentifyOptions& o,
                                    std::vector<ModelOrders> candidates, double parsimony_percent) {
  const double fraction = o.validation_fraction > 0.0 ? o.validation_fraction : 0.3;
  const Prepared p = prepare(data, o, fraction);
  for (ModelOrders& c : candidates) c.nk = p.nk;
  OrderSearch search;
  search.structure = o.structure;
  search.candidates = std::move(candidates);
  search.pem = o.pem;
  search.validation = o.validation;
  search.parsimony_percent = parsimony_percent;
  return OrderIdentification{compare_orders(p.est, p.val, search), p.nk, p.delay, fraction};
}

}  // namespace fesctl::ident
