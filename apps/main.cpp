// beeview: the command line. Parses options, calls the libraries, reports.
#include <malloc.h>

#include <string>
#include <vector>

#include "cli_app.h"

int main(int argc, char** argv) {
  // Loading a large scene grows many big vectors; letting the heap grow in
  // 256 MiB steps (instead of fresh mmaps per allocation) avoids most of the
  // page faults and makes large OBJ files load faster (docs/renderer.md).
  mallopt(M_TOP_PAD, 256 << 20);
  return beeview::app::run_cli(std::vector<std::string>(argv, argv + argc));
}
