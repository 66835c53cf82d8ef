#include "cli/reading_options.h"

namespace pcan::cli {

void addReadingOptions(CLI::App& cmd, ReadingOptions& options) {
  cmd.add_flag(
      "--drop-invalid", options.dropInvalid,
      "Drop points with NaN/inf coordinates (text files: every line that does not fit the columns) instead of failing");
  cmd.add_flag("--partial", options.partial,
               "PTX: read a scan that holds fewer points than its header says (the rest invalid pixels)");
  cmd.add_option("--columns", options.columns,
                 "Text files (xyz, txt, csv, pts): what each column holds, e.g. x,y,z,r,g,b,i,nx,ny,nz,skip,NAME");
}

}  // namespace pcan::cli
