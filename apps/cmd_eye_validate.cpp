// beeview eye validate (issue 5, in progress)
#include "cli_common.h"
namespace beeview::app {
void add_eye_validate(CLI::App& eye) { (void)eye; }
}  // namespace beeview::app
