#include "track/sinks/au_plot_sink.h"

#include "motion/aus_csv.h"
#include "track/au_plot.h"

namespace facsimile::track {

void AuPlotSink::finish(StageTimes& times) {
  StageClock clock(times.write);
  writeAuPlot(path_, motion::readAusCsv(ausCsv_), fps_, title_);
}

}  // namespace facsimile::track
