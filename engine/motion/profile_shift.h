// One-dimensional profiles of a feature's window and how far a band of them has
// moved (issue 20): the eyes' lid margins (eye_appearance.h) and the lips' borders
// and corners (lip_appearance.h) are each an edge across a profile — a row's mean
// over some columns, or a column's over some rows — found again in a later frame as
// the shift of the neutral profile that matches that band best, to a fraction of a
// sample. A shift along the profile, not a displacement of the whole window: what a
// feature's parts do against each other.
#pragma once

#include <vector>

namespace facsimile::motion {

// The mean over columns [from, to) of each row of a rows × columns window (row-major).
std::vector<double> rowProfile(const std::vector<float>& window, int rows, int columns, int from, int to);
// The mean over rows [from, to) of each column.
std::vector<double> columnProfile(const std::vector<float>& window, int rows, int columns, int from, int to);

// How far samples [from, to) of `now` have moved back along the profile against
// `neutral`: the shift, up to `steps` of `step` samples each way, of the neutral
// profile that matches them best (NCC; an edge moved by -shift shows at sample i what
// the neutral showed at i + shift), the smallest of the best (a flat band matches
// every shift alike). Rows run down, so for a row profile the shift is a rise.
// `match`, if given, gets the best NCC (-1 where either band is flat).
double profileShift(const std::vector<double>& now, const std::vector<double>& neutral, int from, int to, int steps,
                    double step, double* match = nullptr);

}  // namespace facsimile::motion
