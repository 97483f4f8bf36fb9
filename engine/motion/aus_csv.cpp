#include "motion/aus_csv.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/error.h"

namespace facsimile::motion {

namespace {

// OpenFace 2.0's intensities and presences, in its order, and the project's extras.
const std::vector<std::string> kOpenFaceIntensities = {"AU01", "AU02", "AU04", "AU05", "AU06", "AU07",
                                                       "AU09", "AU10", "AU12", "AU14", "AU15", "AU17",
                                                       "AU20", "AU23", "AU25", "AU26", "AU45"};
const std::vector<std::string> kOpenFacePresences = {"AU01", "AU02", "AU04", "AU05", "AU06", "AU07",
                                                     "AU09", "AU10", "AU12", "AU14", "AU15", "AU17",
                                                     "AU20", "AU23", "AU25", "AU26", "AU28", "AU45"};
const std::vector<std::string> kExtras = {"AU18",   "AU24",   "AU27",   "AU28",   "AU43",   "AU01_L",
                                          "AU01_R", "AU02_L", "AU02_R", "AU04_L", "AU04_R", "AU12_L",
                                          "AU12_R", "AU15_L", "AU15_R", "AU45_L", "AU45_R"};

std::string cell(const AuReadings& readings, const std::string& au, bool presence) {
  const auto found = readings.find(au);
  if (found == readings.end() || !std::isfinite(found->second)) return "";
  return presence ? (found->second >= 1.0 ? "1" : "0") : ausNumber(found->second, 2);
}

}  // namespace

const std::vector<AusColumn>& ausColumns() {
  static const std::vector<AusColumn> columns = [] {
    std::vector<AusColumn> out;
    for (const auto& au : kOpenFaceIntensities) out.push_back({au, false});
    for (const auto& au : kOpenFacePresences) out.push_back({au, true});
    for (const auto& au : kExtras) out.push_back({au, false});
    // AU28 is OpenFace's as a presence only: its intensity is an extra, its presence
    // stays where OpenFace writes it.
    for (const auto& au : kExtras)
      if (std::find(kOpenFacePresences.begin(), kOpenFacePresences.end(), au) == kOpenFacePresences.end())
        out.push_back({au, true});
    return out;
  }();
  return columns;
}

AuReadings readingsOf(const std::vector<std::string>& names, const std::vector<double>& values) {
  if (names.size() != values.size()) throw Error("readingsOf: expected one value per AU name");
  AuReadings out;
  for (size_t i = 0; i < names.size(); ++i) out[names[i]] = values[i];
  return out;
}

std::string ausNumber(double v, int decimals) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  // A value that rounds to zero from below prints as "-0.00": zero has no sign here.
  if (text[0] == '-') {
    bool zero = true;
    for (const char* c = text + 1; *c; ++c) zero = zero && (*c == '0' || *c == '.');
    if (zero) return std::string(text + 1);
  }
  return text;
}

void writeAusHeader(std::ostream& out) {
  out << "frame, face_id, timestamp, confidence, success";
  for (const AusColumn& c : ausColumns()) out << ", " << c.au << (c.presence ? "_c" : "_r");
  out << "\n";
}

void writeAusRow(std::ostream& out, int frame, int faceId, double fps, double confidence, bool success,
                 const AuReadings& readings) {
  static const AuReadings none;
  const AuReadings& read = success ? readings : none;
  out << frame << ", " << faceId << ", " << ausNumber((frame - 1) / fps, 3) << ", " << ausNumber(confidence, 2) << ", "
      << (success ? 1 : 0);
  for (const AusColumn& c : ausColumns()) out << ", " << cell(read, c.au, c.presence);
  out << "\n";
}

AusTable readAusCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("'" + path + "': cannot be read");
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    size_t start = 0;
    for (;;) {
      const size_t comma = line.find(',', start);
      std::string cell = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
      while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\r')) cell.pop_back();
      cells.push_back(cell);
      if (comma == std::string::npos) return cells;
      start = comma + 1;
    }
  };
  std::ostringstream expected;
  writeAusHeader(expected);
  std::string line;
  if (!std::getline(in, line) || line + "\n" != expected.str())
    throw InputError("'" + path + "': not an aus.csv (its header differs from what track writes)");
  AusTable table;
  table.header = split(line);
  const auto& columns = ausColumns();
  for (const AusColumn& c : columns)
    if (!c.presence) table.intensities[c.au];
  int row = 1;
  const auto number = [](const std::string& text) {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
    return v;
  };
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != table.header.size())
      throw InputError("'" + path + "': row " + std::to_string(row) + " has " + std::to_string(cells.size()) +
                       " columns, the header " + std::to_string(table.header.size()));
    try {
      table.faceId.push_back(std::stoi(cells[1]));
      table.success.push_back(std::stoi(cells[4]) != 0);
      for (size_t i = 0; i < columns.size(); ++i)
        if (!columns[i].presence)
          table.intensities[columns[i].au].push_back(
              cells[5 + i].empty() ? std::numeric_limits<double>::quiet_NaN() : number(cells[5 + i]));
    } catch (const std::logic_error&) {
      throw InputError("'" + path + "': row " + std::to_string(row) + " holds a cell that is not a number");
    }
  }
  return table;
}

}  // namespace facsimile::motion
