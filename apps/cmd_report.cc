// jamscale report DIR: the report alone, redrawn from DIR/analysis.json.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "report.h"

namespace jamscale::cli {

void add_report(CLI::App& root) {
  auto dir = std::make_shared<std::string>();
  CLI::App* rep = root.add_subcommand("report", "Write DIR/report.html and DIR/report.md (gnuplot figures) from DIR/analysis.json.");
  rep->add_option("dir", *dir, "Directory written by jamscale pipeline")->required();
  rep->callback([dir] { std::printf("jamscale report: %s\n", write_report(*dir).c_str()); });
}

}  // namespace jamscale::cli
