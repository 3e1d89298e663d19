#pragma once
// The host backend's port::Log writes each message to stderr and also keeps it, so tests can
// check what the core reported (the model store's storage failures). Thread-safe.

#include <string>
#include <vector>

namespace beckon::port::host {

/// The messages logged since the start or the last ClearLog, oldest first.
std::vector<std::string> LoggedMessages();
void ClearLog();

}  // namespace beckon::port::host
