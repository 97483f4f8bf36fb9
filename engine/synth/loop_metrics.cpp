#include "synth/loop_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace facsimile::synth {

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) throw Error("pearson: series of different lengths");
  const double n = static_cast<double>(a.size());
  if (a.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  if (saa <= 1e-12 || sbb <= 1e-12) return std::numeric_limits<double>::quiet_NaN();
  return sab / std::sqrt(saa * sbb);
}

double meanAbsError(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) throw Error("meanAbsError: series of different lengths");
  if (a.empty()) return 0.0;
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) sum += std::abs(a[i] - b[i]);
  return sum / static_cast<double>(a.size());
}

std::vector<std::string> coupledAus(const std::string& au) {
  // engine/motion/action_units.cpp: AU25/26/27 are stages of the mouth's opening,
  // AU43/45 one closure split by its duration, AU45_L/_R each eye's closure either way.
  // AU10's raised upper lip parts the lips (FACS scores 10+25 at its strong
  // intensities; our face shows the mouth's inside between them).
  if (au == "AU10") return {"AU25"};
  if (au == "AU25") return {"AU26", "AU27"};
  if (au == "AU26") return {"AU25", "AU27"};
  if (au == "AU27") return {"AU25", "AU26"};
  if (au == "AU43") return {"AU45", "AU45_L", "AU45_R"};
  if (au == "AU45") return {"AU43", "AU45_L", "AU45_R"};
  if (au == "AU45_L") return {"AU43", "AU45", "AU45_R"};
  if (au == "AU45_R") return {"AU43", "AU45", "AU45_L"};
  return {};
}

bool SequenceScore::correlationMet() const {
  return std::all_of(driven.begin(), driven.end(), [](const DrivenScore& s) { return s.met(); });
}

SequenceScore scoreSequence(const AuCurves& truth, const AuCurves& recovered, const std::vector<bool>& use) {
  size_t frames = 0;
  for (const auto& [name, curve] : recovered) frames = std::max(frames, curve.size());
  for (const auto& [name, curve] : recovered)
    if (curve.size() != frames) throw Error("scoreSequence: recovered " + name + " has another length");
  for (const auto& [name, curve] : truth)
    if (curve.size() != frames) throw Error("scoreSequence: truth " + name + " has " + std::to_string(curve.size()) +
                                            " frames, the recovered curves " + std::to_string(frames));
  if (!use.empty() && use.size() != frames) throw Error("scoreSequence: frame mask of another length");
  auto kept = [&](const std::vector<double>& curve) {
    std::vector<double> out;
    for (size_t i = 0; i < curve.size(); ++i)
      if (use.empty() || use[i]) out.push_back(curve[i]);
    return out;
  };
  // NaN (an empty cell: not read in that frame) counts for nothing.
  auto peak = [](const std::vector<double>& v) {
    double p = 0.0;
    for (double x : v)
      if (std::isfinite(x)) p = std::max(p, x);
    return p;
  };
  auto anyRead = [](const std::vector<double>& v) {
    return std::any_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };

  SequenceScore score;
  score.frames = static_cast<int>(kept(std::vector<double>(frames)).size());
  std::vector<std::string> driven, coupled;
  for (const auto& [name, curve] : truth) {
    if (peak(curve) <= 0.0) continue;
    driven.push_back(name);
    for (const auto& c : coupledAus(name)) coupled.push_back(c);
    DrivenScore s;
    s.au = name;
    const std::vector<double> t = kept(curve);
    s.truthPeak = peak(t);
    const auto found = recovered.find(name);
    // A column of empty cells is an AU the tracker does not read; within a column,
    // the frames it read.
    const std::vector<double> all = found != recovered.end() ? kept(found->second) : std::vector<double>{};
    s.read = anyRead(all);
    if (s.read) {
      std::vector<double> tr, r;
      for (size_t i = 0; i < all.size(); ++i)
        if (std::isfinite(all[i])) tr.push_back(t[i]), r.push_back(all[i]);
      s.correlation = pearson(tr, r);
      s.meanAbsError = meanAbsError(tr, r);
      s.recoveredPeak = peak(r);
    }
    score.driven.push_back(s);
  }
  auto in = [](const std::vector<std::string>& list, const std::string& name) {
    return std::find(list.begin(), list.end(), name) != list.end();
  };
  for (const auto& [name, curve] : recovered) {
    if (in(driven, name)) continue;
    const std::vector<double> read = kept(curve);
    if (!anyRead(read)) continue;
    const double p = peak(read);
    if (in(coupled, name)) {
      if (score.coupledAu.empty() || p > score.coupled) score.coupledAu = name, score.coupled = p;
    } else if (score.leakAu.empty() || p > score.leak) {
      score.leakAu = name, score.leak = p;
    }
  }
  return score;
}

}  // namespace facsimile::synth
