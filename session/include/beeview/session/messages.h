// beeview session: how the session library tells the user what it is doing.
#pragma once

#include <functional>
#include <string>

namespace beeview::session {

// Receives one line for the user ("generating the demo scene (1000000
// triangles) in DIR ..."), without a program prefix or a newline. Libraries
// never print: the command line prints these lines on stderr, Python decides
// for itself. An empty sink drops them.
using MessageSink = std::function<void(const std::string& line)>;

}  // namespace beeview::session
