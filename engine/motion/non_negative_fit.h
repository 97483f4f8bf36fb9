// The non-negative mix of a few known signatures that explains a few measures: how
// AUs that move the same parts in different proportions are told apart (issue 20) —
// AU09 and AU10 by the nose's wings against the upper lip, AU07 and a closure by the
// lower lids against the eyes' picture.
//
// Exact non-negative least squares for a handful of columns: every subset of them
// is solved by its normal equations, and the answer is the fewest columns that
// explain the measures to within `tolerance` of their squared size beyond the best
// fit (a measure explained by one AU is that AU, not a blend that fits it as well),
// the best fit among those.
#pragma once

#include <vector>

namespace facsimile::motion {

// `columns[j]` is AU j's measures at full intensity (each as long as `measures`);
// returns each AU's share, >= 0. At most 8 columns.
std::vector<double> nonNegativeFit(const std::vector<double>& measures, const std::vector<std::vector<double>>& columns,
                                   double tolerance = 0.01);

}  // namespace facsimile::motion
