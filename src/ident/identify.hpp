#pragma once
// The whole identification procedure of a recorded test in one call, as the thesis runs
// it (§5.7.2-5.7.3, §6.3.3; Schauer et al. 2002 §3.2, §4.1): cut the start-up transient,
// remove mean or linear drift, split off a validation part, find nk by correlation
// analysis (optional), estimate, validate. `fesctl identify` and the experiment sessions
// both use it.
#include <optional>

#include "fesctl/ident/dataset.hpp"
#include "fesctl/ident/delay.hpp"
#include "fesctl/ident/estimate.hpp"
#include "fesctl/ident/order_selection.hpp"
#include "fesctl/ident/pem.hpp"
#include "fesctl/ident/preprocess.hpp"
#include "fesctl/ident/validation.hpp"

namespace fesctl::ident {

struct IdentifyOptions {
  ModelStructure structure = ModelStructure::arx;
  ModelOrders orders;          ///< orders.nk is used unless auto_delay
  bool auto_delay = false;     ///< nk by estimate_delay() on the estimation part
  DelayOptions delay;
  Detrend detrend = Detrend::mean;
  double transient_s = 0.0;    ///< cut from the start first (thesis §5.7.3: 1 s)
  double validation_fraction = 0.0;  ///< 0: validate on the estimation data
  PemOptions pem;
  ValidationOptions validation;
  void validate() const;
};

struct Identification {
  Estimate estimate;
  ValidationReport validation;   ///< on the validation part (or the estimation data)
  bool validated_on_fresh_data = false;
  ModelOrders orders;            ///< with the nk actually used
  std::optional<DelayEstimate> delay;
  Trend input_trend;             ///< removed before estimation
  Trend output_trend;
  Dataset estimation_data;       ///< pre-processed
  Dataset validation_data;
};

Identification identify(const Dataset& data, const IdentifyOptions& options);

/// Same pre-processing and nk, then compare_orders() over candidates (validation fraction
/// 0.3 when options.validation_fraction is 0). The nk found is written to each candidate.
struct OrderIdentification {
  OrderComparison comparison;
  int nk = 0;
  std::optional<DelayEstimate> delay;
  double validation_fraction = 0.3;
};
OrderIdentification identify_orders(const Dataset& data, const IdentifyOptions& options,
                                    std::vector<ModelOrders> candidates, double parsimony_percent = 0.5);

}  // namespace fesctl::ident
