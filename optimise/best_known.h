#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tcopt::coordinator {

/// The lowest objective value a long global search found for one case in one model version
/// (tests/data/best-known-optima.json, written by scripts/record-best-known.py): what an
/// optimisation's result is measured against.
struct BestKnownOptimum {
  std::string case_name;  ///< the case's "name"
  std::string objective;  ///< the objective's label, e.g. "QF7"
  double value = 0.0;
  std::vector<double> coefficients;  ///< every A'_i of the curve, highest order first
  std::string method;                ///< how it was found (found_by.method)
  nlohmann::json record;             ///< the file's whole entry (found_by: grid sizes, polishes)
};

/// A file of best known optima, all of one model version.
struct BestKnownOptima {
  std::string file;
  std::string model_version;
  std::vector<BestKnownOptimum> optima;
};

/// Reads the file; throws InputError naming the file and field for a missing or malformed
/// field, a non-finite value, or the same case and objective twice.
BestKnownOptima read_best_known_optima(const std::string& path);

/// The entry of `case_name` and `objective`, or nullptr.
const BestKnownOptimum* find_best_known(const BestKnownOptima& optima, const std::string& case_name,
                                        const std::string& objective);

/// optimum.json's "best_known" for a run of `case_name` on `objective` that ended at `found`
/// (nullopt when its best point is unusable), in the model `model_version`:
///  - the entry's value, file, method, and `gap_percent` = 100 (found − best) / |best| (null
///    without a usable result), when the file has the case in this model version;
///  - {"value": null, "reason": ...} when the file has no entry for it, or is of another
///    model version (its values are then not comparable).
nlohmann::json best_known_json(const BestKnownOptima& optima, const std::string& case_name,
                               const std::string& objective, std::optional<double> found,
                               const std::string& model_version);

}  // namespace tcopt::coordinator
