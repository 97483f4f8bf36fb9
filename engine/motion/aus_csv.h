// aus.csv: OpenFace FeatureExtraction's layout for Action Units (frame, face_id,
// timestamp, confidence, success, AUxx_r..., AUxx_c...), separator ", ", frames
// numbered from 1 as OpenFace numbers them. One writer and one reader, so that what
// `track` reads and what `synth` rendered (truth_aus.csv) compare column for column.
#pragma once

#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace facsimile::motion {

// aus.csv's layout, the one writer of it: `track` writes what it read, `synth` the
// truth it rendered (truth_aus.csv), so the two compare column for column.
void writeAusHeader(std::ostream& out);
// One row; `intensities` (0-5) in actionUnitNames() order, written as 0 when
// !success. Presence (AUxx_c) is intensity >= 1.
void writeAusRow(std::ostream& out, int frame, double fps, double confidence, bool success,
                 const std::vector<double>& intensities);

// An aus.csv read back: per frame its success flag, per AU its intensity curve.
struct AusTable {
  std::vector<std::string> header;  // the column names, as written
  std::vector<bool> success;
  std::map<std::string, std::vector<double>> intensities;  // "AU01" → per frame
};
// InputError naming the file for a missing file, a header other than
// writeAusHeader's or a malformed row.
AusTable readAusCsv(const std::string& path);

}  // namespace facsimile::motion
