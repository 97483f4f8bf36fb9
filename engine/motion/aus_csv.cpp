#include "motion/aus_csv.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/error.h"
#include "motion/action_units.h"

namespace facsimile::motion {

namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

}  // namespace

void writeAusHeader(std::ostream& out) {
  out << "frame, face_id, timestamp, confidence, success";
  for (const auto& au : actionUnitNames()) out << ", " << au << "_r";
  for (const auto& au : actionUnitNames()) out << ", " << au << "_c";
  out << "\n";
}

void writeAusRow(std::ostream& out, int frame, double fps, double confidence, bool success,
                 const std::vector<double>& intensities) {
  const size_t count = actionUnitNames().size();
  if (intensities.size() != count) throw Error("writeAusRow: expected one intensity per AU column");
  char timestamp[32];
  std::snprintf(timestamp, sizeof timestamp, "%.3f", (frame - 1) / fps);
  out << frame << ", 0, " << timestamp << ", " << number(confidence) << ", " << (success ? 1 : 0);
  for (size_t i = 0; i < count; ++i) out << ", " << number(success ? intensities[i] : 0.0);
  for (size_t i = 0; i < count; ++i) out << ", " << (success && intensities[i] >= 1.0 ? 1 : 0);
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
  const auto& names = actionUnitNames();
  for (const auto& au : names) table.intensities[au];
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != table.header.size())
      throw InputError("'" + path + "': row " + std::to_string(row) + " has " + std::to_string(cells.size()) +
                       " columns, the header " + std::to_string(table.header.size()));
    try {
      table.success.push_back(std::stoi(cells[4]) != 0);
      for (size_t i = 0; i < names.size(); ++i) table.intensities[names[i]].push_back(std::stod(cells[5 + i]));
    } catch (const std::logic_error&) {
      throw InputError("'" + path + "': row " + std::to_string(row) + " holds a cell that is not a number");
    }
  }
  return table;
}

}  // namespace facsimile::motion
