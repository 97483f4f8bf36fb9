// aus.csv: OpenFace 2.0 FeatureExtraction's layout for Action Units, read by its
// users' scripts as it is (pandas.read_csv(path, skipinitialspace=True)):
//
//   frame, face_id, timestamp, confidence, success,
//   AU01_r ... AU45_r   (OpenFace's 17 intensities, its order),
//   AU01_c ... AU45_c   (its 18 presences: the same and AU28, its order),
//   then the project's extras, AU18 AU24 AU27 AU28 AU43 and the one-sided columns,
//   _r then _c (AU28's presence is OpenFace's already, so only its intensity is an
//   extra) — after all of OpenFace's, so that a script that picks OpenFace's columns by their
// place finds them where OpenFace puts them.
//
// Separator ", ", frames numbered from 1 as OpenFace numbers them, the timestamp in
// seconds with three decimals, confidence and intensities with two (never "-0.00",
// never an exponent), presences 0 or 1. A cell the tracker did not read — an AU it
// does not measure, or any AU in a frame without a face — is left empty (pandas
// reads NaN), never written as a number it did not measure. One writer and one
// reader, so that what `track` reads and what `synth` rendered (truth_aus.csv)
// compare column for column.
#pragma once

#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace facsimile::motion {

// aus.csv's AU columns after the first five, in order: an AU and whether the column
// is its presence (_c) or its intensity (_r).
struct AusColumn {
  std::string au;
  bool presence = false;
};
const std::vector<AusColumn>& ausColumns();

// One frame's readings: AU name → intensity 0-5. An AU not in the map has no
// reading in that frame; its cells are left empty. Presence is intensity >= 1.
using AuReadings = std::map<std::string, double>;
// `names[i]` → `values[i]`: the readings of an estimator (actionUnitNames() order).
AuReadings readingsOf(const std::vector<std::string>& names, const std::vector<double>& values);

// aus.csv's header line.
void writeAusHeader(std::ostream& out);
// One row. `faceId` is the track's face (0, 1, ... by first appearance). A frame
// with !success has its AU cells empty whatever `readings` holds.
void writeAusRow(std::ostream& out, int frame, int faceId, double fps, double confidence, bool success,
                 const AuReadings& readings);
// `v` as aus.csv writes it with `decimals` decimals: fixed, no exponent, "-0.00" as "0.00".
std::string ausNumber(double v, int decimals);

// An aus.csv read back: per frame its face, success flag, per AU its intensity curve
// (NaN where a cell is empty).
struct AusTable {
  std::vector<std::string> header;  // the column names, as written
  std::vector<int> faceId;
  std::vector<bool> success;
  std::map<std::string, std::vector<double>> intensities;  // "AU01" → per frame, every _r column
};
// InputError naming the file for a missing file, a header other than
// writeAusHeader's or a malformed row.
AusTable readAusCsv(const std::string& path);

}  // namespace facsimile::motion
